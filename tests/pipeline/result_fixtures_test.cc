// Each malformed result of tests/data/bad/result-*.json against its README row: read_result
// (pipeline/result_json.h) rejects it with the documented one-line message.
#include <gtest/gtest.h>

#include "pipeline/result_json.h"
#include "support/bad_inputs.h"

namespace echoloc {
namespace {

TEST(ResultFixtures, RejectsEveryBadFixtureAsDocumented) {
  const std::vector<testing::BadInput> rows = testing::bad_inputs("result-");
  EXPECT_GE(rows.size(), 8u);
  for (const testing::BadInput& f : rows) {
    SCOPED_TRACE(f.file);
    const std::string path = testing::kBadInputs + "/" + f.file;
    testing::expect_message(testing::input_error([&] { read_result(path); }), path, f.where, f.problem, {"solution "});
  }
  testing::expect_table_covers_every_file("result-");
}

}  // namespace
}  // namespace echoloc
