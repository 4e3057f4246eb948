// The HTML evaluation report (report/report.h): its structure, parsed back with pugixml, and
// the page as headless Chromium shows it: no console errors, the segment table built and
// sortable (the inline script marks it ready), the expected rows, and a screenshot that is not
// blank. Chromium (Debian package `chromium`, installed by scripts/setup.sh) must be present:
// without it the test fails.
#include "report/report.h"

#include <chrono>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <signal.h>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>
#include <pugixml.hpp>

#include "evaluation/evaluate.h"
#include "maps/feature_map.h"

extern char** environ;

namespace echoloc {
namespace {

namespace fs = std::filesystem;
const std::string kData = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data";

// Five single scans in the good map, scored by a canned method, one segment of each kind:
// top-1; top-1 but ambiguous; correct at rank 2; wrong; no solution. Four are pictured.
struct Evaluated {
  FeatureMap map = read_map(kData + "/good-map.json");
  SonarLog log;
  std::vector<SegmentOutcome> outcomes;
  Evaluated() {
    log = read_log(kData + "/good-log.json");
    const Frame scan = log.frames[0];
    log.frames.clear();
    for (int k = 0; k < 5; ++k) {
      Frame f = scan;
      f.t = k;
      f.truth = f.odom = Pose2{0.5 + 0.5 * k, 1.0, 0.0};
      log.frames.push_back(f);
    }
    const SegmentMethod canned = [this](int, int last) {
      const Pose2 truth = *log.frames[last].truth, twin{4.0 - truth.x, 3.0 - truth.y, truth.theta + 3.14159};
      RelocationResult r;
      const std::vector<std::vector<Pose2>> poses = {{truth}, {truth, twin}, {twin, truth}, {twin}, {}};
      for (const Pose2& p : poses[last]) r.solutions.push_back({p, 2, 0.01, 1, {{0, 1, 0.0}}});
      return r;
    };
    outcomes = evaluate(canned, log, EvaluationConfig{});
  }
};

void load_html(const std::string& html, pugi::xml_document& doc) {
  const pugi::xml_parse_result ok = doc.load_string(html.c_str(), pugi::parse_default | pugi::parse_doctype);
  ASSERT_TRUE(ok) << ok.description() << " at offset " << ok.offset;
}

int rows(const pugi::xml_document& doc) {
  return static_cast<int>(doc.select_nodes("//table[@id='segments']/tbody/tr").size());
}

TEST(Report, HoldsTablesPlotsAndAPicturePerCase) {
  const Evaluated e;
  ASSERT_EQ(e.outcomes.size(), 5u);
  const std::string html = html_report(e.map, e.log, e.outcomes, ReportConfig{});
  EXPECT_EQ(html.rfind("<!DOCTYPE html><html lang=\"en\">", 0), 0u) << html.substr(0, 80);
  pugi::xml_document doc;
  load_html(html, doc);
  EXPECT_EQ(rows(doc), 5);
  EXPECT_EQ(doc.select_nodes("//table[@class='summary']//tr").size(), 11u);
  // Segments 0 and 3 name one place (one solution each), and 3 is the twin: wrong.
  EXPECT_EQ(doc.select_nodes("//table[@class='summary']//td[text()='2, 1']").size(), 1u);
  EXPECT_EQ(doc.select_nodes("//svg[contains(@class, 'plot')]").size(), 3u);
  EXPECT_EQ(doc.select_nodes("//section[@class='case']").size(), 4u);
  EXPECT_EQ(doc.select_nodes("//section[@class='case']/svg//g[@class='solutions']").size(), 4u);
  EXPECT_EQ(doc.select_nodes("//a[starts-with(@href, '#case-')]").size(), 4u);
  const char* outcomes[] = {"top-1", "top-1", "lower rank", "wrong", "no solution"};
  const pugi::xpath_node_set cells = doc.select_nodes("//table[@id='segments']/tbody/tr/td[3]");
  ASSERT_EQ(cells.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_STREQ(cells[k].node().child_value(), outcomes[k]);
  // Self-contained: nothing loaded from elsewhere.
  EXPECT_EQ(doc.select_nodes("//*[@src]").size(), 0u);
  EXPECT_EQ(doc.select_nodes("//link").size(), 0u);
  EXPECT_EQ(html.find("<td/>"), std::string::npos);  // HTML parsers would not close it
}

TEST(Report, DrawsAtMostMaxPictures) {
  const Evaluated e;
  ReportConfig c;
  c.max_pictures = 2;
  pugi::xml_document doc;
  load_html(html_report(e.map, e.log, e.outcomes, c), doc);
  EXPECT_EQ(doc.select_nodes("//section[@class='case']").size(), 2u);
  EXPECT_EQ(doc.select_nodes("//td[text()='(not drawn)']").size(), 2u);
}

// Runs argv (PATH lookup) with stdout and stderr into files; kills its process group after
// `timeout`. Returns the exit status, or -1 if it could not start or timed out.
int run(const std::vector<std::string>& args, const fs::path& out, const fs::path& err, std::chrono::seconds timeout) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (spawned != 0) return -1;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(-pid, SIGKILL);  // helpers Chromium may leave behind
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    if (end > start && ::access((dirs.substr(start, end - start) + "/" + name).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

TEST(Report, OpensInHeadlessChromium) {
  ASSERT_TRUE(on_path("chromium")) << "chromium is not installed (scripts/setup.sh installs the Debian package)";
  const Evaluated e;
  const fs::path dir = fs::temp_directory_path() / ("echoloc-report-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path page = dir / "report.html", shot = dir / "shot.png", dom = dir / "dom.html",
                 log = dir / "chromium.log";
  std::ofstream(page) << html_report(e.map, e.log, e.outcomes, ReportConfig{});

  // One launch: the DOM after the scripts ran, the console on stderr, and a screenshot.
  const int status =
      run({"chromium", "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
           "--user-data-dir=" + (dir / "profile").string(), "--enable-logging=stderr", "--v=0",
           "--window-size=1000,1400", "--screenshot=" + shot.string(), "--dump-dom", "file://" + page.string()},
          dom, log, std::chrono::seconds(120));
  const std::string console = read_text(log), after = read_text(dom);
  ASSERT_EQ(status, 0) << console;
  for (std::size_t at = console.find("CONSOLE"); at != std::string::npos; at = console.find("CONSOLE", at + 1))
    ADD_FAILURE() << "console message: " << console.substr(at, console.find('\n', at) - at);
  EXPECT_EQ(console.find("Uncaught"), std::string::npos) << console;
  EXPECT_NE(after.find("data-ready=\"true\""), std::string::npos) << "the table script did not run";
  const std::size_t table = after.find("<table id=\"segments\""), end = after.find("</table>", table);
  ASSERT_NE(table, std::string::npos);
  int tr = 0;
  for (std::size_t at = after.find("<tr", table); at < end; at = after.find("<tr", at + 1)) ++tr;
  EXPECT_EQ(tr, 1 + 5);  // the header row and one per segment

  // The screenshot: decoded with libpng, many colours and plenty of ink.
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&image, shot.c_str())) << image.message;
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> pixels(PNG_IMAGE_SIZE(image));
  ASSERT_TRUE(png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) << image.message;
  EXPECT_EQ(image.width, 1000u);
  std::set<unsigned> colours;
  std::size_t ink = 0;
  for (std::size_t i = 0; i + 2 < pixels.size(); i += 3) {
    colours.insert(pixels[i] << 16 | pixels[i + 1] << 8 | pixels[i + 2]);
    ink += pixels[i] + pixels[i + 1] + pixels[i + 2] < 600;
  }
  EXPECT_GE(colours.size(), 50u);
  EXPECT_GE(ink, pixels.size() / 3 / 100) << "under 1 % of the screenshot is not white";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace echoloc
