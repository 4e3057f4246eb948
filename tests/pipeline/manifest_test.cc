// The batch manifest reader (pipeline/manifest.h): every malformed manifest of
// tests/data/bad/manifest-*.json rejected with its README row's one-line message, and good
// manifests read with their defaults and their paths taken from the manifest's folder.
#include "pipeline/manifest.h"

#include <filesystem>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/errors.h"
#include "support/bad_inputs.h"

namespace echoloc {
namespace {

namespace fs = std::filesystem;
const std::string kData = std::string(ECHOLOC_SOURCE_DIR) + "/tests/data";

TEST(ManifestFixtures, RejectsEveryBadFixtureAsDocumented) {
  const std::vector<testing::BadInput> rows = testing::bad_inputs("manifest-");
  EXPECT_GE(rows.size(), 10u);
  for (const testing::BadInput& f : rows) {
    SCOPED_TRACE(f.file);
    const std::string path = testing::kBadInputs + "/" + f.file;
    testing::expect_message(testing::input_error([&] { read_manifest(path); }), path, f.where, f.problem, {"job "});
  }
  testing::expect_table_covers_every_file("manifest-");
}

TEST(Manifest, ReadsJobsWithDefaultsAndPathsFromItsFolder) {
  const std::string text = R"({"format": "echoloc-manifest/1", "jobs": [
      {"name": "first", "map": "good-map.json", "log": "good-log.json"},
      {"name": "second.run_2", "map": ")" +
                           kData + R"(/good-map.json", "log": "good-log.json", "window": 3, "stride": 7}]})";
  const Manifest m = parse_manifest(text, "m.json", kData);
  ASSERT_EQ(m.jobs.size(), 2u);
  EXPECT_EQ(m.jobs[0].name, "first");
  EXPECT_EQ(fs::path(m.jobs[0].map), fs::path(kData) / "good-map.json");
  EXPECT_EQ(fs::path(m.jobs[0].log), fs::path(kData) / "good-log.json");
  EXPECT_EQ(m.jobs[0].window, 1);
  EXPECT_EQ(m.jobs[0].stride, 1);
  EXPECT_EQ(m.jobs[1].map, kData + "/good-map.json") << "absolute paths stay as they are";
  EXPECT_EQ(m.jobs[1].window, 3);
  EXPECT_EQ(m.jobs[1].stride, 7);
}

TEST(Manifest, RejectsOutOfRangeCountsAndNamesThatAreNotFileNames) {
  const std::string job = R"("map": "good-map.json", "log": "good-log.json")";
  for (const std::string& bad : std::vector<std::string>{
           R"("name": "a", "window": -1, )" + job, R"("name": "a", "stride": 2.5, )" + job,
           R"("name": "a", "window": 1e12, )" + job, R"("name": "a", "stride": true, )" + job, R"("name": "", )" + job,
           R"("name": ".hidden", )" + job, R"("name": "a/b", )" + job, R"("name": 3, )" + job,
           R"("name": "a", "map": 3, "log": "good-log.json")", R"("name": "a", "map": ".", "log": "good-log.json")",
           R"("name": "a", "map": "good-map.json", "log": "")"}) {
    SCOPED_TRACE(bad);
    const std::string text = R"({"format": "echoloc-manifest/1", "jobs": [{)" + bad + "}]}";
    const std::string message = testing::input_error([&] { parse_manifest(text, "m.json", kData); });
    EXPECT_EQ(message.rfind("m.json: job 0: ", 0), 0u) << message;
  }
}

}  // namespace
}  // namespace echoloc
