// lcplan-plan-bench --json through the real binary: a map name with quotes, backslashes and
// control characters comes back unchanged in the run and summary lines.
#include "tests/tools/run_tool.h"

namespace lcplan::tools_test {
namespace {

TEST_F(ToolsJsonTest, PlanBenchRoundTripsAnAwkwardMapName) {
  // lcplan-plan-bench takes comma-separated map names: this one has no comma.
  RunResult r = RunTool(dir_.path(), "lcplan-prep",
                        {"bundle", map_path_.string(), "-o",
                         (dir_.path() / (kAwkward + ".lcmap")).string(), "--resolution-m", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = RunTool(dir_.path(), "lcplan-plan-bench",
              {"--maps", dir_.path().string(), "--map", kAwkward, "--robot", "first_order",
               "--planners", "dirt_rand", "--problems", "1", "--seeds", "1", "--min-separation-m",
               "5", "--max-iterations", "200", "--budget-ms", "5000", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::vector<Json> lines = JsonLines(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  EXPECT_EQ(lines[0].at("map"), kAwkward);
  EXPECT_EQ(lines[0].at("planner"), "dirt_rand");
  EXPECT_EQ(lines[0].at("iterations"), 200);
  EXPECT_EQ(lines[1].at("summary").at(0).at("map"), kAwkward);
  EXPECT_EQ(lines[1].at("robot"), "first_order");
}

}  // namespace
}  // namespace lcplan::tools_test
