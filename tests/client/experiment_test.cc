// lcplan experiment's pieces without a server: config parsing, the result file (partial lines,
// duplicates, a changed config), and the paper's normalisation and aggregation on a hand-made
// result set with known answers.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "client/experiment/aggregate.h"
#include "client/experiment/config.h"
#include "client/experiment/results.h"
#include "gtest/gtest.h"

namespace lcplan::client::experiment {
namespace {

using Json = nlohmann::json;

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("lcplan_experiment_test_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

// ParseConfig's message for `text`, which it must refuse (`note` goes with that failure).
std::string Refusal(const std::string& text, const std::string& note = "") {
  const absl::Status s = ParseConfig(text, ".").status();
  EXPECT_FALSE(s.ok()) << note;
  return std::string(s.message());
}

TEST(Config, ShippedQuickConfigExpands) {
  absl::StatusOr<ExperimentConfig> c =
      LoadConfig(std::string(LCPLAN_SOURCE_DIR) + "/bench/experiments/quick.yaml");
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->maps.size(), 3u);
  EXPECT_EQ(c->robots.size(), 2u);
  EXPECT_EQ(c->seeds, (std::vector<uint64_t>{1, 2}));
  for (const auto& m : c->maps) EXPECT_EQ(c->problems.at(m).size(), 3u) << m;
  // 2 robots x 3 maps x 3 problems x 2 seeds x (3 x 3 DIRT + 3 others) = 432.
  const std::vector<RunSpec> runs = ExpandRuns(*c);
  EXPECT_EQ(runs.size(), 432u);
  std::set<std::string> keys;
  for (const RunSpec& r : runs) keys.insert(r.key());
  EXPECT_EQ(keys.size(), runs.size());
  absl::StatusOr<ExperimentConfig> paper =
      LoadConfig(std::string(LCPLAN_SOURCE_DIR) + "/bench/experiments/paper.yaml");
  ASSERT_TRUE(paper.ok()) << paper.status().message();
  EXPECT_EQ(ExpandRuns(*paper).size(), 21600u);
}

const char* const kTiny = R"(
maps: [M]
robots: [first_order]
planners: [{name: dirt_ma, blossom: [1, 8]}, sst]
seeds: 2
budget_ms: 200
problems:
  M:
    - {start: [1, 2, 0.5], goal: [3, 4], lower_bound_s: 2.5, bottleneck_clearance_m: .inf}
)";

TEST(Config, ParsesAndNamesWhatIsWrong) {
  absl::StatusOr<ExperimentConfig> c = ParseConfig(kTiny, ".");
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(ExpandRuns(*c).size(), 6u);
  EXPECT_TRUE(std::isinf(c->problems.at("M")[0].bottleneck_clearance_m));
  std::string error = Refusal(std::string(kTiny) + "budget: 3\n");
  EXPECT_NE(error.find("unknown key \"budget\""), std::string::npos) << error;
  error = Refusal(
      "maps: [M, N]\nrobots: [a]\nplanners: [sst]\nseeds: 1\nproblems: {M: "
      "[{start: [1, 2], goal: [3, 4]}]}\n");
  EXPECT_NE(error.find("no problems listed for map N"), std::string::npos) << error;
  error = Refusal(
      "maps: [M]\nrobots: [a]\nplanners: [sst]\nseeds: 1\nproblems: {M: "
      "[{start: [1], goal: [3, 4]}]}\n");
  EXPECT_NE(error.find("problems.M[0].start"), std::string::npos) << error;
}

// A planner entry takes parameters (sent as planner_params; the server refuses a name the planner
// does not declare); any other key in an entry is refused, so that a parameter written beside
// name and blossom cannot be ignored and measure the default.
TEST(Config, PlannerEntriesTakeParamsAndRefuseOtherKeys) {
  const std::string rest =
      "maps: [M]\nrobots: [a]\nseeds: 1\nproblems: {M: [{start: [1, 2, 0], goal: [3, 4]}]}\n";
  absl::StatusOr<ExperimentConfig> c = ParseConfig(
      "planners: [{name: dirt_ma, blossom: 8, params: {use_pruning: 0, "
      "medial_weight: 0.25}}, sst]\n" +
          rest,
      ".");
  ASSERT_TRUE(c.ok()) << c.status().message();
  const std::map<std::string, std::string> want = {{"medial_weight", "0.25"}, {"use_pruning", "0"}};
  EXPECT_EQ(c->planners[0].params, want);
  EXPECT_TRUE(c->planners[1].params.empty());
  const std::vector<RunSpec> runs = ExpandRuns(*c);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].params, want);
  EXPECT_TRUE(runs[1].params.empty());
  EXPECT_NE(CanonicalJson(*c).find(R"("params":{"medial_weight":"0.25","use_pruning":"0"})"),
            std::string::npos)
      << CanonicalJson(*c);

  std::string error = Refusal("planners: [{name: dirt_ma, use_prunning: 0}]\n" + rest);
  EXPECT_NE(error.find("planners[] entry dirt_ma: unknown key \"use_prunning\""), std::string::npos)
      << error;
  error = Refusal("planners: [{name: dirt_ma, params: [1]}]\n" + rest);
  EXPECT_NE(error.find("planners[].params of dirt_ma must be a mapping"), std::string::npos)
      << error;
  error = Refusal(
      "planners: [{name: dirt_ma, blossom: [1, 8]}, {name: dirt_ma, "
      "blossom: 8, params: {use_pruning: 0}}]\n" +
      rest);
  EXPECT_NE(error.find("planners lists dirt_ma blossom 8 twice"), std::string::npos) << error;
  // A config without parameters keeps its canonical text.
  c = ParseConfig(kTiny, ".");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(CanonicalJson(*c).find("params"), std::string::npos);
}

// problems_file must name a regular file: a device or a pipe would be read without end.
TEST(Config, ProblemsFileThatIsNotARegularFileIsRefused) {
  for (const char* file : {"/dev/zero", "/tmp"}) {
    const std::string error = Refusal(
        std::string("maps: [M]\nrobots: [a]\nplanners: [sst]\nseeds: 1\nproblems_file: ") + file);
    EXPECT_NE(error.find(std::string("problems_file ") + file + " is not a regular file"),
              std::string::npos)
        << error;
  }
}

// Found by lcplan-fuzz-experiment-config: a name that is not UTF-8 was accepted, and the JSON the
// config is echoed into then threw out of CanonicalJson (the program aborted). It is refused,
// named, in any string of the config; well-formed multi-byte names are fine.
TEST(Config, StringsThatAreNotUtf8AreRefused) {
  const std::string rest =
      "maps: [M]\nrobots: [a]\nplanners: [sst]\nseeds: 1\nproblems: {M: [{start: [1, 2, 0], "
      "goal: [3, 4]}]}\n";
  for (const std::string bad :
       {"inl\xa2ine", "cut\xe2\x82", "over\xc0\xaflong", "sur\xed\xa0\x80"}) {
    const std::string error = Refusal("name: \"" + bad + "\"\n" + rest, bad);
    EXPECT_NE(error.find("name is not valid UTF-8"), std::string::npos) << error;
  }
  const std::string error =
      Refusal("maps: [\"M\xff\"]\nrobots: [a]\nplanners: [sst]\nseeds: 1\nproblems: {M: []}\n");
  EXPECT_NE(error.find("maps entry is not valid UTF-8"), std::string::npos) << error;
  absl::StatusOr<ExperimentConfig> c = ParseConfig(
      "name: \"Stra\xc3\x9f"
      "e \xe2\x86\x92 \xf0\x9f\x9a\x97\"\n" +
          rest,
      ".");
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_NE(CanonicalJson(*c).find("Stra\xc3\x9f"
                                   "e"),
            std::string::npos);
}

TEST(Config, CanonicalJsonChangesWithTheRunsOnly) {
  absl::StatusOr<ExperimentConfig> a = ParseConfig(kTiny, ".");
  absl::StatusOr<ExperimentConfig> b = ParseConfig(std::string(kTiny) + "inflight: 7\n", ".");
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(CanonicalJson(*a), CanonicalJson(*b));
  b->seeds.push_back(3);
  EXPECT_NE(CanonicalJson(*a), CanonicalJson(*b));
}

TEST(Results, RefusesAnotherConfigAndReadsEachRunOnce) {
  const std::string dir = TempDir("results");
  std::string error;
  ASSERT_TRUE(PrepareOutputDir(dir, R"({"seeds":[1,2],"budget_ms":200})", &error)) << error;
  ASSERT_TRUE(PrepareOutputDir(dir, R"({"seeds":[1,2],"budget_ms":200})", &error)) << error;
  EXPECT_FALSE(PrepareOutputDir(dir, R"({"seeds":[1,2,3],"budget_ms":200})", &error));
  EXPECT_NE(error.find("differs in: seeds"), std::string::npos) << error;
  {
    std::ofstream out(dir + "/" + kRunsFile);
    out << R"({"key":"a","v":1})"
        << "\n"
        << R"({"key":"b","v":2})"
        << "\n"
        << R"({"key":"a","v":3})"
        << "\n"
        << R"({"key":"c","v":)";  // cut off mid-line
  }
  const std::vector<Json> lines = ReadResults(dir, &error);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["v"], 1);
  EXPECT_EQ(lines[1]["key"], "b");
  ResultWriter w;
  ASSERT_TRUE(w.Open(dir, &error)) << error;
  ASSERT_TRUE(w.Append(Json{{"key", "c"}, {"v", 4}}));
  const std::vector<Json> after = ReadResults(dir, &error);
  ASSERT_EQ(after.size(), 3u);
  EXPECT_EQ(after[2]["v"], 4);
  std::filesystem::remove_all(dir);
}

// Two planners, two problems, one seed (values chosen so every answer is known):
//   problem 0: rand cost 20 (first 30 at 1.0 s / it 100), ma cost 10 (first 12 at 0.5 s / it 50)
//              -> best 10, time scale 1.0 s, iteration scale 100; LB 5, open (clearance 1.0)
//   problem 1: rand unsolved, ma cost 40 (first 40 at 2.0 s / it 400) -> best 40; LB 20, narrow
std::vector<Json> HandMade() {
  auto run = [](const char* planner, int problem, bool solved, double cost, double first_s,
                double first_it, double first_cost, Json trace, double lb, double clearance) {
    return Json{{"key", std::string(planner) + std::to_string(problem)},
                {"robot", "first_order"},
                {"map", "M"},
                {"planner", planner},
                {"blossom", 8},
                {"problem", problem},
                {"seed", 1},
                {"solved", solved},
                {"cost_s", solved ? Json(cost) : Json(nullptr)},
                {"first_solution_s", solved ? Json(first_s) : Json(nullptr)},
                {"first_solution_iteration", solved ? Json(first_it) : Json(nullptr)},
                {"first_solution_cost_s", solved ? Json(first_cost) : Json(nullptr)},
                {"iterations", 1000},
                {"elapsed_s", 4.0},
                {"lower_bound_s", lb},
                {"bottleneck_clearance_m", clearance},
                {"cost_trace", trace}};
  };
  return {run("dirt_rand", 0, true, 20, 1.0, 100, 30, Json{{1.0, 100, 30}, {2.0, 300, 20}}, 5, 1.0),
          run("dirt_ma", 0, true, 10, 0.5, 50, 12, Json{{0.5, 50, 12}, {1.5, 200, 10}}, 5, 1.0),
          run("dirt_rand", 1, false, 0, 0, 0, 0, Json::array(), 20, 0.3),
          run("dirt_ma", 1, true, 40, 2.0, 400, 40, Json{{2.0, 400, 40}}, 20, 0.3)};
}

TEST(Aggregate, NormalisesByTheBestCostAndTheSlowestFirstSolution) {
  std::vector<RunRecord> r = RecordsFromJson(HandMade());
  const auto scales = Normalise(&r);
  EXPECT_DOUBLE_EQ(scales.at("first_order/M/0").best_cost_s, 10.0);
  EXPECT_DOUBLE_EQ(scales.at("first_order/M/0").time_scale_s, 1.0);
  EXPECT_DOUBLE_EQ(scales.at("first_order/M/0").iteration_scale, 100.0);
  EXPECT_DOUBLE_EQ(scales.at("first_order/M/1").best_cost_s, 40.0);
  EXPECT_DOUBLE_EQ(r[0].norm_cost, 2.0);
  EXPECT_DOUBLE_EQ(r[0].norm_first_cost, 3.0);
  EXPECT_DOUBLE_EQ(r[1].norm_first_time, 0.5);
  EXPECT_DOUBLE_EQ(r[1].norm_first_iteration, 0.5);
  EXPECT_TRUE(std::isinf(r[2].norm_cost));
  EXPECT_DOUBLE_EQ(r[3].norm_first_time, 1.0);

  const std::vector<GroupSummary> s = Summarise(r, "first_order");
  ASSERT_EQ(s.size(), 2u);
  const GroupSummary& rand = s[0];
  const GroupSummary& ma = s[1];
  EXPECT_EQ(rand.group, "dirt_rand_b8");
  EXPECT_EQ(rand.solved, 1);
  EXPECT_EQ(rand.runs, 2);
  EXPECT_DOUBLE_EQ(rand.median_norm_cost, 2.0);
  EXPECT_DOUBLE_EQ(rand.median_cost_over_lower_bound, 4.0);
  EXPECT_EQ(rand.narrow_solved, 0);
  EXPECT_EQ(rand.narrow_runs, 1);
  EXPECT_TRUE(std::isnan(rand.narrow_median_cost_over_lb));
  EXPECT_DOUBLE_EQ(rand.open_median_cost_over_lb, 4.0);
  EXPECT_EQ(ma.solved, 2);
  EXPECT_DOUBLE_EQ(ma.median_norm_cost, 1.0);
  EXPECT_DOUBLE_EQ(ma.median_norm_first_cost, 1.1);
  EXPECT_DOUBLE_EQ(ma.median_first_solution_s, 1.25);
  EXPECT_DOUBLE_EQ(ma.median_first_solution_iteration, 225.0);
  EXPECT_DOUBLE_EQ(ma.median_cost_over_lower_bound, 2.0);
  EXPECT_EQ(ma.narrow_solved, 1);

  const Paired p = PairedRatio(r, "first_order", "dirt_ma_b8", "dirt_rand_b8");
  EXPECT_EQ(p.pairs, 1);
  EXPECT_DOUBLE_EQ(p.cost, 0.5);
  EXPECT_DOUBLE_EQ(p.first_cost, 0.4);
  EXPECT_DOUBLE_EQ(p.first_time, 0.5);
  EXPECT_DOUBLE_EQ(p.first_iteration, 0.5);
  const std::string md = MarkdownTables(r, "first_order");
  EXPECT_NE(md.find("| dirt_ma_b8 | 2/2 | 1.000 | 1.100 | 1.250 | 225 | 2.000 |"),
            std::string::npos)
      << md;
}

TEST(Aggregate, CurvesFollowTheCostTraces) {
  std::vector<RunRecord> r = RecordsFromJson(HandMade());
  const auto scales = Normalise(&r);
  const Curves c = ComputeCurves(r, "first_order", scales);
  ASSERT_EQ(c.time_grid.size(), static_cast<size_t>(kCurvePoints));
  // The grid reaches the longest run: elapsed 4.0 s over problem 0's 1.0 s scale.
  EXPECT_NEAR(c.time_grid.back(), 4.0, 1e-9);
  const Curve& ma = c.vs_time.at("dirt_ma_b8");
  const Curve& rand = c.vs_time.at("dirt_rand_b8");
  // Before any first solution: nothing solved, infinite cost.
  EXPECT_EQ(ma.solved_share.front(), 0.0);
  EXPECT_TRUE(std::isinf(ma.median.front()));
  // At the end: ma solved both at the best cost; rand solved one of two (median infinite).
  EXPECT_DOUBLE_EQ(ma.solved_share.back(), 1.0);
  EXPECT_DOUBLE_EQ(ma.median.back(), 1.0);
  EXPECT_DOUBLE_EQ(rand.solved_share.back(), 0.5);
  EXPECT_TRUE(std::isinf(rand.median.back()));
  EXPECT_DOUBLE_EQ(rand.q1.back(), std::numeric_limits<double>::infinity());
  // Share solved never decreases and the cost never increases along the grid.
  for (size_t i = 1; i < c.time_grid.size(); ++i) {
    EXPECT_GE(ma.solved_share[i], ma.solved_share[i - 1]);
    EXPECT_LE(ma.median[i], ma.median[i - 1]);
  }
  // Where the median is finite before the end: at normalised time t in [0.5, 1) problem 0's
  // ma run has cost 12 (1.2) and problem 1's none yet, so the median is infinite; from 1.5 on
  // problem 0 is at 10 and problem 1 (scale 2 s) at 40 once t >= 1: median 1.0.
  for (size_t i = 0; i < c.time_grid.size(); ++i) {
    const double t = c.time_grid[i];
    if (t >= 0.5 && t < 1.0) {
      EXPECT_DOUBLE_EQ(ma.solved_share[i], 0.5) << t;
    }
    if (t >= 1.5) {
      EXPECT_DOUBLE_EQ(ma.median[i], 1.0) << t;
    }
  }
}

}  // namespace
}  // namespace lcplan::client::experiment
