// lcplan-plan-bench --json through the real binary: a map name with quotes, backslashes and
// control characters comes back unchanged in the run and summary lines.
#include <optional>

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

// Each run line's cost_trace is its anytime curve: [iteration, time_s, cost_s] of every
// improvement, iterations increasing and costs decreasing, from the first solution to the returned
// cost. With an iteration cap a run is deterministic, so a shorter cap ends at the longer run's
// curve at that iteration: what bench/plan/anytime_table.py relies on.
TEST_F(ToolsJsonTest, PlanBenchCostTraceIsTheAnytimeCurveOfTheRun) {
  const fs::path bundle = dir_.path() / "block.lcmap";
  RunResult r =
      RunTool(dir_.path(), "lcplan-prep",
              {"bundle", map_path_.string(), "-o", bundle.string(), "--resolution-m", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto run = [&](int iterations) {
    RunResult out = RunTool(
        dir_.path(), "lcplan-plan-bench",
        {"--maps", dir_.path().string(), "--map", "block", "--robot", "first_order", "--planners",
         "dirt_rand", "--problems", "3", "--seeds", "1", "--min-separation-m", "12",
         "--max-iterations", std::to_string(iterations), "--budget-ms", "60000", "--json"});
    EXPECT_EQ(out.exit_code, 0) << out.out;
    std::vector<Json> lines = JsonLines(out.out);
    if (!lines.empty()) lines.pop_back();  // the summary
    return lines;
  };
  const std::vector<Json> full = run(4000);
  const std::vector<Json> half = run(2000);
  ASSERT_EQ(full.size(), 3u);
  ASSERT_EQ(half.size(), 3u);
  int traced = 0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    const Json& trace = full[i].at("cost_trace");
    if (!full[i].at("solved").get<bool>()) {
      EXPECT_TRUE(trace.empty());
      continue;
    }
    ++traced;
    ASSERT_FALSE(trace.empty());
    EXPECT_EQ(trace.front().at(0), full[i].at("first_solution_iteration"));
    EXPECT_EQ(trace.front().at(2), full[i].at("first_solution_cost_s"));
    EXPECT_EQ(trace.back().at(2), full[i].at("cost_s"));
    EXPECT_EQ(trace.size(), full[i].at("improvements").get<std::size_t>());
    std::optional<double> at_half;
    for (std::size_t k = 0; k < trace.size(); ++k) {
      if (k > 0) {
        EXPECT_GT(trace[k].at(0).get<double>(), trace[k - 1].at(0).get<double>());
        EXPECT_LT(trace[k].at(2).get<double>(), trace[k - 1].at(2).get<double>());
      }
      if (trace[k].at(0).get<double>() <= 2000) at_half = trace[k].at(2).get<double>();
    }
    EXPECT_EQ(half[i].at("solved").get<bool>(), at_half.has_value());
    if (at_half.has_value()) {
      EXPECT_EQ(half[i].at("cost_s").get<double>(), *at_half);
    }
  }
  EXPECT_GE(traced, 2);
}

class PlanBenchParamsTest : public ToolsJsonTest {
 protected:
  void SetUp() override {
    ToolsJsonTest::SetUp();
    const RunResult r = RunTool(dir_.path(), "lcplan-prep",
                                {"bundle", map_path_.string(), "-o",
                                 (dir_.path() / "block.lcmap").string(), "--resolution-m", "0.5"});
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  // One problem, one seed, 200 iterations on the block map, with `args` added.
  RunResult Bench(std::vector<std::string> args) {
    std::vector<std::string> all = {"--maps",
                                    dir_.path().string(),
                                    "--map",
                                    "block",
                                    "--robot",
                                    "first_order",
                                    "--problems",
                                    "1",
                                    "--seeds",
                                    "1",
                                    "--min-separation-m",
                                    "12",
                                    "--max-iterations",
                                    "200",
                                    "--budget-ms",
                                    "60000",
                                    "--json"};
    all.insert(all.end(), args.begin(), args.end());
    return RunTool(dir_.path(), "lcplan-plan-bench", all);
  }
};

// A misspelt parameter must not measure the default: it is refused before any run, naming it.
TEST_F(PlanBenchParamsTest, RefusesAParameterNoPlannerDeclares) {
  const RunResult r = Bench({"--planners", "dirt_rand", "--param", "use_prunning=0"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "");  // no run was made
  EXPECT_NE(r.err.find("unknown parameter 'use_prunning': none of the selected planners "
                       "(dirt_rand) declares it; no planner declares a parameter of that name"),
            std::string::npos)
      << r.err;
}

// A parameter of another planner than the selected ones is refused too, naming who declares it.
TEST_F(PlanBenchParamsTest, RefusesAParameterOnlyUnselectedPlannersDeclare) {
  const RunResult r = Bench({"--planners", "dirt_rand,sst", "--param", "medial_weight=0.5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("unknown parameter 'medial_weight': none of the selected planners "
                       "(dirt_rand, sst) declares it; declared by dirt_ma"),
            std::string::npos)
      << r.err;
}

// A parameter some of the selected planners declare applies to those only, and every run line
// records the values its planner used (given or default).
TEST_F(PlanBenchParamsTest, EachRunRecordsTheParametersItUsed) {
  const RunResult r = Bench({"--planners", "dirt_rand,sst", "--param", "use_pruning=0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<Json> lines = JsonLines(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  for (std::size_t i = 0; i < 2; ++i) {
    const Json& params = lines[i].at("params");
    if (lines[i].at("planner") == "dirt_rand") {
      EXPECT_EQ(params.at("use_pruning"), "0");
      EXPECT_EQ(params.at("map_heuristic"), "0");  // the default
    } else {
      EXPECT_EQ(lines[i].at("planner"), "sst");
      EXPECT_FALSE(params.contains("use_pruning")) << params;
      EXPECT_TRUE(params.contains("pruning_radius")) << params;
    }
  }
  EXPECT_EQ(lines[2].at("params"), Json({{"use_pruning", "0"}}));
}

}  // namespace
}  // namespace lcplan::tools_test
