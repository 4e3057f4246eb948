#include "support/bad_inputs.h"

#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "geometry/errors.h"

namespace echoloc::testing {

std::vector<BadInput> bad_inputs(const std::string& prefix) {
  std::vector<BadInput> rows;
  std::ifstream in(kBadInputs + "/README.md");
  EXPECT_TRUE(in) << "missing " << kBadInputs << "/README.md";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `" + prefix, 0) != 0) continue;
    std::vector<std::string> cells;  // the first three backticked cells of the row
    std::size_t at = 0;
    while (cells.size() < 3) {
      const std::size_t open = line.find('`', at);
      const std::size_t close = open == std::string::npos ? open : line.find('`', open + 1);
      if (close == std::string::npos) break;
      cells.push_back(line.substr(open + 1, close - open - 1));
      at = close + 1;
    }
    EXPECT_EQ(cells.size(), 3u) << "malformed README row: " << line;
    if (cells.size() == 3) rows.push_back({cells[0], cells[1], cells[2]});
  }
  return rows;
}

void expect_table_covers_every_file(const std::string& prefix) {
  std::set<std::string> listed;
  for (const BadInput& f : bad_inputs(prefix)) {
    EXPECT_TRUE(listed.insert(f.file).second) << "listed twice: " << f.file;
    EXPECT_TRUE(std::filesystem::exists(kBadInputs + "/" + f.file)) << "listed but missing: " << f.file;
  }
  for (const auto& entry : std::filesystem::directory_iterator(kBadInputs)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory()) continue;  // images/: the images the grid YAMLs name
    if (name != "README.md" && name.rfind(prefix, 0) == 0) {
      EXPECT_TRUE(listed.count(name)) << "not in the README table, so not covered: " << name;
    }
  }
}

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, nothing thrown";
  return "";
}

void expect_message(const std::string& message, const std::string& source, const std::string& where,
                    const std::string& problem, std::initializer_list<const char*> index_words) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message.find('\r'), std::string::npos) << message;
  const bool top_level = where.empty() || where == "-";
  const std::string prefix = source + ": " + (top_level ? "" : where + ": ");
  EXPECT_EQ(message.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "' in: " << message;
  if (top_level) {
    for (const char* word : index_words) EXPECT_EQ(message.find(word), std::string::npos) << message;
  }
  EXPECT_NE(message.find(problem), std::string::npos) << "expected '" << problem << "' in: " << message;
}

}  // namespace echoloc::testing
