#include "pipeline/manifest.h"

#include <cctype>
#include <filesystem>
#include <set>

#include "maps/json_support.h"

namespace echoloc {
namespace {

namespace fs = std::filesystem;
using json_support::describe;
using json_support::Json;
using json_support::key_name;
using json_support::quote;

constexpr std::size_t kMaxBytes = 16u << 20;
constexpr std::string_view kFormat = "echoloc-manifest/1";
constexpr std::size_t kMaxName = 100;

bool name_ok(const std::string& s) {
  if (s.empty() || s.size() > kMaxName || s[0] == '.') return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return true;
}

std::string path_field(const Json& job, const char* key, const std::string& source, const std::string& where,
                       const std::string& folder) {
  const auto it = job.find(key);
  if (it == job.end()) json_support::fail(source, where, key_name(key) + " is missing");
  if (!it->is_string() || it->get_ref<const std::string&>().empty())
    json_support::fail(source, where, key_name(key) + " must be a non-empty string, got " + describe(*it));
  const fs::path given = it->get<std::string>();
  const std::string path = given.is_absolute() || folder.empty() ? given.string() : (fs::path(folder) / given).string();
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status))
    json_support::fail(source, where, key_name(key) + " " + quote(given.string()) + ": no such file");
  if (fs::is_directory(status))
    json_support::fail(source, where, key_name(key) + " " + quote(given.string()) + ": is a directory");
  return path;
}

int count_field(const Json& job, const char* key, const std::string& source, const std::string& where) {
  const auto it = job.find(key);
  if (it == job.end()) return 1;
  if (!it->is_number_integer() || it->get<long long>() < 1 || it->get<long long>() > 1'000'000'000)
    json_support::fail(source, where, key_name(key) + " must be an integer of at least 1, got " + describe(*it));
  return static_cast<int>(it->get<long long>());
}

}  // namespace

Manifest parse_manifest(std::string_view text, const std::string& source, const std::string& folder) {
  const Json root = json_support::parse(text, source, kMaxBytes, {{"jobs", "job"}});
  if (!root.is_object()) json_support::fail(source, "", "top level must be a JSON object");
  json_support::check_format(root, source, kFormat);
  for (const auto& [key, value] : root.items())
    if (key != "format" && key != "jobs")
      json_support::fail(source, "", "unknown key " + key_name(key) + " (expected format, jobs)");
  const auto jobs = root.find("jobs");
  if (jobs == root.end()) json_support::fail(source, "", "\"jobs\" is missing");
  if (!jobs->is_array()) json_support::fail(source, "", "\"jobs\" must be an array, got " + describe(*jobs));
  if (jobs->empty()) json_support::fail(source, "", "\"jobs\" is empty");
  Manifest m;
  std::set<std::string> names;
  for (std::size_t i = 0; i < jobs->size(); ++i) {
    const Json& j = (*jobs)[i];
    const std::string where = "job " + std::to_string(i);
    if (!j.is_object()) json_support::fail(source, where, "expected an object, got " + describe(j));
    for (const auto& [key, value] : j.items())
      if (key != "name" && key != "map" && key != "log" && key != "window" && key != "stride")
        json_support::fail(source, where,
                           "unknown key " + key_name(key) + " (expected name, map, log, window, stride)");
    ManifestJob job;
    const auto name = j.find("name");
    if (name == j.end()) json_support::fail(source, where, "\"name\" is missing");
    if (!name->is_string() || !name_ok(name->get<std::string>()))
      json_support::fail(source, where,
                         "\"name\" must be a file name of letters, digits, '.', '_' and '-' (not starting with '.', "
                         "at most 100), got " +
                             describe(*name));
    job.name = name->get<std::string>();
    if (!names.insert(job.name).second)
      json_support::fail(source, where, "\"name\" " + quote(job.name) + " is used by an earlier job");
    job.map = path_field(j, "map", source, where, folder);
    job.log = path_field(j, "log", source, where, folder);
    job.window = count_field(j, "window", source, where);
    job.stride = count_field(j, "stride", source, where);
    m.jobs.push_back(std::move(job));
  }
  return m;
}

Manifest read_manifest(const std::string& path) {
  return parse_manifest(json_support::read_file(path, kMaxBytes), path, fs::path(path).parent_path().string());
}

}  // namespace echoloc
