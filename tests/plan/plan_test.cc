#include "lcplan/plan/plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <mutex>
#include <thread>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/util/Console.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/plan/dirt.h"
#include "core/plan/goal.h"
#include "core/plan/planners.h"
#include "core/plan/world_checker.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/dynamics/ompl_space.h"
#include "lcplan/learn/controller.h"
#include "lcplan/medial/vector_field.h"
#include "lcplan/plan/problems.h"
#include "lcplan/train/datagen.h"
#include "lcplan/train/train.h"
#include "tests/support/connected_at.h"
#include "tests/support/shipped_maps.h"
#include "tests/support/timing.h"

namespace lcplan::plan {
namespace {

using Clock = std::chrono::steady_clock;

const char* const kPlanners[] = {"dirt_rand", "dirt_lc", "dirt_ma", "rrt_lc", "sst", "rrt"};

// The committed first-order model when present; otherwise a small one trained here on a tiny
// dataset (a real, if weaker, controller).
std::shared_ptr<const learn::Controller> LoadOrTrainController() {
  const std::string path = std::string(LCPLAN_SOURCE_DIR) + "/models/first_order.lcm";
  if (std::filesystem::exists(path)) {
    auto c = learn::Controller::Load(path);
    EXPECT_TRUE(c.ok()) << c.status();
    if (c.ok()) return *c;
  }
  const dynamics::Robot robot{dynamics::FirstOrderParams{}};
  train::DatagenOptions d;
  d.controls = 40000;
  d.probes = 2000;
  d.threads = 1;
  auto data = train::GenerateDataset(robot, d);
  EXPECT_TRUE(data.ok()) << data.status();
  train::TrainOptions t;
  t.max_epochs = 15;
  auto trained = train::TrainController(*data, t);
  EXPECT_TRUE(trained.ok()) << trained.status();
  auto c = learn::Controller::FromProto(trained->model, "test-model");
  EXPECT_TRUE(c.ok()) << c.status();
  return *c;
}

// Berlin_0_256 (25.6 m square) with the first-order robot and its controller; built once per
// test process.
const PlanWorld& MapWorld() {
  static const PlanWorld* const kWorld = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    auto bundle = lcplan::testing::BuildShippedBundle("Berlin_0_256");
    EXPECT_TRUE(bundle.ok()) << bundle.status();
    auto* w = new PlanWorld;
    w->bundle = *bundle;
    w->controller = LoadOrTrainController();
    w->robot = w->controller->robot();
    return w;
  }();
  return *kWorld;
}

const std::vector<Problem>& MapProblems() {
  static const std::vector<Problem>* const kProblems = [] {
    ProblemOptions o;
    o.min_separation_m = 10.0;  // the 256 maps are half the 512 maps' size
    auto p = GenerateProblems(MapWorld(), 20, /*seed=*/5, o);
    EXPECT_TRUE(p.ok()) << p.status();
    return new std::vector<Problem>(*p);
  }();
  return *kProblems;
}

PlanQuery QueryFor(const std::string& planner, const Problem& p, double budget_ms,
                   std::uint64_t seed) {
  PlanQuery q;
  q.planner = planner;
  q.start = p.start;
  q.goal = p.goal;
  q.budget_ms = budget_ms;
  q.seed = seed;
  return q;
}

// `q` validated against `w`; the test fails (and the call aborts) when it is not valid.
ValidQuery Valid(const PlanWorld& w, const PlanQuery& q) {
  absl::StatusOr<ValidQuery> v = ValidQuery::Create(w, q);
  EXPECT_TRUE(v.ok()) << v.status();
  return *std::move(v);
}

TEST(ValidateQuery, NamesTheBadField) {
  PlanWorld w;
  w.free_width_m = 10.0;
  w.free_height_m = 10.0;
  PlanQuery good;
  good.planner = "dirt_rand";
  good.start = {1.0, 1.0, 0.0, 0.0, 0.0};
  good.goal.x_m = 8.0;
  good.goal.y_m = 8.0;
  ASSERT_TRUE(ValidateQuery(w, good).ok());
  struct Case {
    std::function<void(PlanQuery*)> mutate;
    std::string field;
  };
  const Case cases[] = {
      {[](PlanQuery* q) { q->planner = "astar"; }, "planner"},
      {[](PlanQuery* q) { q->blossom = 0; }, "blossom"},
      {[](PlanQuery* q) { q->blossom = 65; }, "blossom"},
      {[](PlanQuery* q) { q->budget_ms = 0; }, "budget_ms"},
      {[](PlanQuery* q) { q->budget_ms = std::nan(""); }, "budget_ms"},
      {[](PlanQuery* q) { q->start.x = std::numeric_limits<double>::infinity(); }, "start.x_m"},
      {[](PlanQuery* q) { q->start.theta = std::nan(""); }, "start.theta_rad"},
      {[](PlanQuery* q) { q->start.x = 11.0; }, "start"},
      {[](PlanQuery* q) { q->goal.y_m = -1.0; }, "goal"},
      {[](PlanQuery* q) { q->goal.tolerance_m = 0.0; }, "goal.tolerance_m"},
      {[](PlanQuery* q) { q->params["range"] = "1"; }, "params"},
      {[](PlanQuery* q) { q->params["use_pruning"] = "maybe"; }, "params[use_pruning]"},
      {[](PlanQuery* q) {
         q->planner = "sst";
         q->params["goal_bias"] = "2";
       },
       "params[goal_bias]"},
      {[](PlanQuery* q) { q->target_cost_ratio = 0.5; }, "target_cost_ratio"},
      {[](PlanQuery* q) { q->target_cost_ratio = std::nan(""); }, "target_cost_ratio"},
      {[](PlanQuery* q) {
         q->planner = "sst";
         q->target_cost_ratio = 1.2;
       },
       "target_cost_ratio"},
  };
  for (const Case& c : cases) {
    PlanQuery q = good;
    c.mutate(&q);
    const absl::Status s = ValidateQuery(w, q);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.field;
    EXPECT_NE(s.message().find(c.field), std::string::npos) << s.message();
  }
  PlanQuery learned = good;
  learned.planner = "dirt_lc";
  EXPECT_EQ(ValidateQuery(w, learned).code(), absl::StatusCode::kFailedPrecondition);
}

TEST(Plan, StartAndGoalInCollisionAreOutcomes) {
  const PlanWorld& w = MapWorld();
  const WorldChecker checker(w);
  // Find a blocked cell and a free problem.
  const Problem& p = MapProblems()[0];
  double bx = -1, by = -1;
  for (double y = 0.5; y < 25 && bx < 0; y += 0.5) {
    for (double x = 0.5; x < 25; x += 0.5) {
      if (checker.ClearanceM(x, y) == 0.0) {
        bx = x;
        by = y;
        break;
      }
    }
  }
  ASSERT_GE(bx, 0.0);
  PlanQuery q = QueryFor("dirt_rand", p, 100, 1);
  q.start.x = bx;
  q.start.y = by;
  ASSERT_TRUE(ValidateQuery(w, q).ok());
  EXPECT_EQ(Plan(w, Valid(w, q), nullptr, nullptr).outcome, Outcome::kStartInvalid);
  q = QueryFor("dirt_rand", p, 100, 1);
  q.goal.x_m = bx;
  q.goal.y_m = by;
  EXPECT_EQ(Plan(w, Valid(w, q), nullptr, nullptr).outcome, Outcome::kGoalInvalid);
}

// Learning, seen against random controls: each learned DIRT planner (dirt_lc, dirt_ma) and
// dirt_rand plan the same 20 seeded problems with the same seeds under the same iteration cap (so
// the result is the same on any machine: the budget never ends a search, and DIRT is
// deterministic), until their first solution. The learned planner must solve at least kMargin more
// problems than dirt_rand, and every solution validates. Two threads share the world. The cap is
// where the difference shows: measured first-solution iterations on these problems put dirt_lc at
// 6, dirt_ma at 7 and dirt_rand at 2 of 20 within 1000 iterations, while at 30000 every planner
// solves (almost) every problem and the comparison would say nothing. (rrt_lc is not compared
// with rrt: per iteration, rrt's k = 8 random controls out-solve the one learned control, 20
// against 10 of 20 within 4000 iterations in one run.)
struct PairedCase {
  std::string learned;
  std::string random;
  std::uint64_t max_iterations;
};

class Statistical : public ::testing::TestWithParam<PairedCase> {};

// Solved problems of MapProblems() by `planner`, seed 100 + i, capped at `max_iterations`; also
// counts trajectories that fail validation.
int SolvedWithinCap(const std::string& planner, std::uint64_t max_iterations, int* invalid,
                    std::string* failures) {
  const PlanWorld& w = MapWorld();
  const std::vector<Problem>& problems = MapProblems();
  std::atomic<int> next{0}, solved{0}, bad{0};
  std::mutex mu;
  auto worker = [&] {
    for (int i = next++; i < static_cast<int>(problems.size()); i = next++) {
      PlanQuery q = QueryFor(planner, problems[i], 120000, 100 + i);
      q.max_iterations = max_iterations;
      q.stop_at_first_solution = true;
      const PlanResult r = Plan(w, Valid(w, q), nullptr, nullptr);
      if (r.outcome != Outcome::kExactSolution) {
        std::lock_guard<std::mutex> lock(mu);
        absl::StrAppend(failures, planner, " problem ", i, ": ", OutcomeName(r.outcome), "\n");
        continue;
      }
      ++solved;
      if (!ValidateTrajectory(w, r.trajectory, &q.goal).ok()) ++bad;
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  *invalid += bad.load();
  return solved.load();
}

TEST_P(Statistical, LearnedControlsSolveMoreThanRandomOnesAtTheSameIterationCap) {
  constexpr int kMargin = 3;
  const PairedCase& c = GetParam();
  int invalid = 0;
  std::string failures;
  const int learned = SolvedWithinCap(c.learned, c.max_iterations, &invalid, &failures);
  const int random = SolvedWithinCap(c.random, c.max_iterations, &invalid, &failures);
  std::printf("%s vs %s at %llu iterations: %d vs %d of %zu solved\n", c.learned.c_str(),
              c.random.c_str(), static_cast<unsigned long long>(c.max_iterations), learned, random,
              MapProblems().size());
  EXPECT_GE(learned, random + kMargin)
      << c.learned << " " << learned << ", " << c.random << " " << random << "\n"
      << failures;
  EXPECT_EQ(invalid, 0);
}

INSTANTIATE_TEST_SUITE_P(AgainstRandomControls, Statistical,
                         ::testing::Values(PairedCase{"dirt_lc", "dirt_rand", 1000},
                                           PairedCase{"dirt_ma", "dirt_rand", 1000}),
                         [](const ::testing::TestParamInfo<PairedCase>& info) {
                           return info.param.learned;
                         });

// Every part of two trajectories is bit-identical: states (position, heading, wheel speeds),
// controls, steps and the step length.
void ExpectSameTrajectory(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.step_s, b.step_s);
  ASSERT_EQ(a.states.size(), b.states.size());
  ASSERT_EQ(a.controls.size(), b.controls.size());
  EXPECT_EQ(a.steps, b.steps);
  for (std::size_t i = 0; i < a.states.size(); ++i) {
    const dynamics::State& s = a.states[i];
    const dynamics::State& t = b.states[i];
    EXPECT_EQ(std::vector<double>({s.x, s.y, s.theta, s.v_left, s.v_right}),
              std::vector<double>({t.x, t.y, t.theta, t.v_left, t.v_right}))
        << "state " << i;
  }
  for (std::size_t i = 0; i < a.controls.size(); ++i) {
    EXPECT_EQ(a.controls[i].left, b.controls[i].left) << "control " << i;
    EXPECT_EQ(a.controls[i].right, b.controls[i].right) << "control " << i;
  }
}

TEST(Determinism, SameSeedAndIterationCapGiveTheSameResult) {
  const PlanWorld& w = MapWorld();
  for (const char* planner : {"dirt_rand", "dirt_lc", "dirt_ma"}) {
    PlanQuery q = QueryFor(planner, MapProblems()[1], 60000, 42);
    q.max_iterations = 6000;
    PlanResult r1, r2;
    std::thread t1([&] { r1 = Plan(w, Valid(w, q), nullptr, nullptr); });
    std::thread t2([&] { r2 = Plan(w, Valid(w, q), nullptr, nullptr); });
    t1.join();
    t2.join();
    SCOPED_TRACE(planner);
    EXPECT_EQ(r1.stats.iterations, q.max_iterations);
    EXPECT_EQ(r1.stats.iterations, r2.stats.iterations);
    EXPECT_EQ(r1.stats.tree_size, r2.stats.tree_size);
    EXPECT_EQ(r1.stats.cost_s, r2.stats.cost_s);
    EXPECT_EQ(r1.outcome, r2.outcome);
    ASSERT_EQ(r1.outcome, Outcome::kExactSolution) << r1.message;
    EXPECT_EQ(r1.stats.cost_trace.size(), r2.stats.cost_trace.size());
    EXPECT_EQ(r1.stats.first_solution_iteration, r2.stats.first_solution_iteration);
    ExpectSameTrajectory(r1.trajectory, r2.trajectory);
    PlanQuery other = q;
    other.seed = 43;
    const PlanResult r3 = Plan(w, Valid(w, other), nullptr, nullptr);
    EXPECT_TRUE(r3.stats.tree_size != r1.stats.tree_size || r3.stats.cost_s != r1.stats.cost_s);
  }
}

// Wall-clock checks (tests/support/timing.h: slack factor, one retry), timed around Plan() by
// the test's own clock. The goal tolerance is 1 mm, so no planner can end on its own before the
// cancel (rrt and rrt_lc stop at their first solution) and every planner must be cancelled.
TEST(Cancellation, StopsWithinTenMilliseconds) {
  const PlanWorld& w = MapWorld();
  for (const char* planner : kPlanners) {
    SCOPED_TRACE(planner);
    PlanQuery q = QueryFor(planner, MapProblems()[2], 3000, 3);
    q.goal.tolerance_m = 1e-3;
    const ValidQuery valid = Valid(w, q);
    PlanResult r;
    // One attempt: sets the flag 40 ms after Plan() started; returns the ms from setting the
    // flag to Plan()'s return.
    auto attempt = [&] {
      std::atomic<bool> flag{false};
      std::atomic<Clock::rep> flagged_at{0};
      std::thread canceller([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(40));
        flagged_at = Clock::now().time_since_epoch().count();
        flag = true;
      });
      r = Plan(
          w, valid, [&] { return flag.load(); }, nullptr);
      const Clock::time_point returned = Clock::now();
      canceller.join();
      const Clock::time_point flagged{Clock::duration(flagged_at.load())};
      return std::chrono::duration<double, std::milli>(returned - flagged).count();
    };
    const double limit_ms = lcplan::testing::ThresholdMs(10.0);
    const double after_ms = lcplan::testing::MeasureWithRetryMs(attempt, limit_ms);
    EXPECT_EQ(r.outcome, Outcome::kCancelled) << OutcomeName(r.outcome) << " " << r.message;
    EXPECT_GE(after_ms, 0.0) << "Plan() returned before the cancel";
    EXPECT_LE(after_ms, limit_ms) << "ms from the cancel to Plan()'s return";
  }
}

// Timed around Plan() by the test's clock: time spent before the planner's own clock starts
// counts too.
TEST(Budget, EndsWithinBudgetPlusOneExpansion) {
  const PlanWorld& w = MapWorld();
  for (const char* planner : kPlanners) {
    for (double budget_ms : {10.0, 100.0}) {
      const PlanQuery q = QueryFor(planner, MapProblems()[3], budget_ms, 9);
      const ValidQuery valid = Valid(w, q);
      PlanResult r;
      SCOPED_TRACE(absl::StrCat(planner, " ", budget_ms, " ms"));
      // One expansion is well under a millisecond; the 25 ms margin covers it plus setup (the
      // goal's attractive field for dirt_ma), result assembly and scheduling noise on a loaded
      // machine. The budget is wall time, so this is a wall-clock check.
      const double limit_ms = budget_ms + lcplan::testing::ThresholdMs(25.0);
      const double wall_ms = lcplan::testing::MeasureWithRetryMs(
          [&] {
            const Clock::time_point t0 = Clock::now();
            r = Plan(w, valid, nullptr, nullptr);
            return lcplan::testing::MsSince(t0);
          },
          limit_ms);
      EXPECT_LE(wall_ms, limit_ms) << "wall time of Plan()";
      EXPECT_LE(r.stats.elapsed_s * 1000.0, wall_ms + 1e-6) << "the planner's clock vs the test's";
      if (r.outcome != Outcome::kExactSolution) {
        EXPECT_GE(r.stats.elapsed_s * 1000.0, budget_ms);
      }
    }
  }
}

// Runs DIRT directly to look at its tree: branch and bound never removes the best path, every
// improvement keeps the tree's invariants, and h never exceeds the true cost-to-go on the
// solution path. An iteration cap ends each search (the same trees on any machine: 4 of the 6
// reach the goal within it), and the checks must have run on at least those 4.
TEST(Dirt, BranchAndBoundKeepsTheBestPathAndHeuristicIsAdmissible) {
  constexpr std::uint64_t kIterations = 10000;
  const PlanWorld& w = MapWorld();
  const WorldChecker checker(w);
  int checked = 0;
  for (const char* planner : {"dirt_rand", "dirt_ma"}) {
    for (int k = 0; k < 3; ++k) {
      const Problem& p = MapProblems()[4 + k];
      auto si = dynamics::MakeSpaceInformation(w.robot, checker.extent());
      const double margin = StepMarginM(w.robot);
      si->setStateValidityChecker([&](const ompl::base::State* s) {
        return checker.StateFree(w.robot, dynamics::FromOmpl(w.robot, s), margin);
      });
      PlanQuery q = QueryFor(planner, p, 400, 11 + k);
      auto base = MakePlanner(w, Valid(w, q), si);
      ASSERT_TRUE(base.ok()) << base.status();
      si->setup();
      auto* dirt = dynamic_cast<Dirt*>((*base)->planner().get());
      ASSERT_NE(dirt, nullptr);
      auto pdef = std::make_shared<ompl::base::ProblemDefinition>(si);
      ompl::base::ScopedState<> start(si);
      dynamics::ToOmpl(w.robot, p.start, start.get());
      pdef->addStartState(start);
      pdef->setGoal(std::make_shared<SpecGoal>(si, w.robot, p.goal));
      dirt->setProblemDefinition(pdef);
      dirt->setup();
      int improvements = 0;
      double last = std::numeric_limits<double>::infinity();
      dirt->SetImprovementCallback([&](const ompl::control::PathControl&, double cost, auto) {
        ++improvements;
        EXPECT_LT(cost, last);
        last = cost;
        EXPECT_TRUE(dirt->CheckInvariants());
      });
      std::uint64_t iterations = 0;
      const auto status = dirt->solve(ompl::base::PlannerTerminationCondition(
          [&iterations] { return iterations++ >= kIterations; }));
      SCOPED_TRACE(absl::StrCat(planner, " problem ", 4 + k));
      EXPECT_TRUE(dirt->CheckInvariants());
      if (status != ompl::base::PlannerStatus::EXACT_SOLUTION) continue;
      ++checked;
      EXPECT_GE(improvements, 1);
      EXPECT_EQ(dirt->best_cost_s(), last);
      const auto costs = dirt->BestPathCosts();
      ASSERT_FALSE(costs.empty());
      const double best = costs.back().first;
      for (const auto& [g, h] : costs) EXPECT_LE(h, best - g + 1e-9);
      EXPECT_GE(best, p.lower_bound_s - 1e-9);
    }
  }
  EXPECT_GE(checked, 4) << "searches with an exact solution, of 6: the checks above ran";
}

// Results that only need a solution use an iteration cap (the budget never ends these searches),
// so they are the same on any machine.
constexpr double kLongBudgetMs = 60000;

// The answer's lower bound is admissible (no exact answer is cheaper), never below the straight
// line, and counts the map: on some problems the way round a block is longer than the line.
TEST(Plan, TheLowerBoundIsAdmissibleAndCountsTheMap) {
  const PlanWorld& w = MapWorld();
  int exact = 0, above_the_line = 0;
  for (std::size_t k = 0; k < MapProblems().size(); ++k) {
    PlanQuery q = QueryFor("dirt_ma", MapProblems()[k], kLongBudgetMs, 3 + k);
    q.max_iterations = 20000;
    const PlanResult r = Plan(w, Valid(w, q), nullptr, {});
    SCOPED_TRACE(absl::StrCat("problem ", k));
    EXPECT_GE(r.stats.lower_bound_s, r.stats.straight_line_bound_s);
    if (r.stats.lower_bound_s > 1.05 * r.stats.straight_line_bound_s) ++above_the_line;
    if (r.outcome != Outcome::kExactSolution) continue;
    ++exact;
    EXPECT_GE(r.stats.cost_s, r.stats.lower_bound_s);
  }
  EXPECT_GE(exact, 16) << "of " << MapProblems().size();
  EXPECT_GE(above_the_line, 2) << "the map's distance never exceeded the straight line by 5 %";
}

// Refinement's schedule: without backoff one iteration in refine_every after the first solution
// is an attempt; with refine_backoff, failed runs widen the gap, so the same iterations make fewer
// attempts (and more expansions), and the answer is still exact and valid.
TEST(Plan, RefineBackoffWidensTheGapWhileAttemptsFail) {
  const PlanWorld& w = MapWorld();
  PlanQuery q = QueryFor("dirt_ma", MapProblems()[8], kLongBudgetMs, 5);
  q.max_iterations = 30000;
  q.params["refine_backoff"] = "0";
  const PlanResult fixed = Plan(w, Valid(w, q), nullptr, {});
  ASSERT_EQ(fixed.outcome, Outcome::kExactSolution) << fixed.message;
  ASSERT_TRUE(fixed.stats.first_solution_iteration.has_value());
  const double after_first = static_cast<double>(q.max_iterations) -
                             static_cast<double>(*fixed.stats.first_solution_iteration);
  EXPECT_NEAR(static_cast<double>(fixed.stats.refine_attempts), after_first / 16.0, 2.0);
  q.params["refine_backoff"] = "4";
  const PlanResult backoff = Plan(w, Valid(w, q), nullptr, {});
  ASSERT_EQ(backoff.outcome, Outcome::kExactSolution) << backoff.message;
  EXPECT_GT(backoff.stats.refine_attempts, 0u);
  EXPECT_LT(backoff.stats.refine_attempts, fixed.stats.refine_attempts / 2);
  EXPECT_TRUE(ValidateTrajectory(w, backoff.trajectory, &q.goal).ok());
}

// target_cost_ratio set to the first solution's own ratio: the same search (same seed) stops right
// there, with that answer, and says why; without it the search runs to its cap.
TEST(Plan, TargetCostRatioStopsAtTheFirstGoodEnoughAnswer) {
  const PlanWorld& w = MapWorld();
  PlanQuery q = QueryFor("dirt_ma", MapProblems()[8], kLongBudgetMs, 5);
  q.max_iterations = 30000;
  const PlanResult full = Plan(w, Valid(w, q), nullptr, {});
  ASSERT_EQ(full.outcome, Outcome::kExactSolution) << full.message;
  ASSERT_GE(full.stats.cost_trace.size(), 2u) << "need an improvement after the first solution";
  EXPECT_EQ(full.stats.iterations, q.max_iterations);
  const CostSample& first = full.stats.cost_trace.front();
  q.target_cost_ratio = first.cost_s / full.stats.lower_bound_s;
  ASSERT_GE(q.target_cost_ratio, 1.0);
  const PlanResult early = Plan(w, Valid(w, q), nullptr, {});
  ASSERT_EQ(early.outcome, Outcome::kExactSolution) << early.message;
  EXPECT_EQ(early.stats.cost_s, first.cost_s);
  EXPECT_LE(early.stats.cost_s, q.target_cost_ratio * early.stats.lower_bound_s);
  EXPECT_EQ(early.stats.iterations, first.iteration);
  EXPECT_EQ(early.stats.cost_trace.size(), 1u);
  EXPECT_NE(early.message.find("stopped early: cost within target_cost_ratio"), std::string::npos)
      << early.message;
  EXPECT_TRUE(ValidateTrajectory(w, early.trajectory, &q.goal).ok());
}

TEST(Plan, ImprovementsStrictlyDecreaseAndValidate) {
  const PlanWorld& w = MapWorld();
  PlanQuery q = QueryFor("dirt_lc", MapProblems()[8], kLongBudgetMs, 5);
  q.max_iterations = 30000;
  std::vector<CostSample> seen;
  bool all_valid = true;
  const PlanResult r = Plan(w, Valid(w, q), nullptr, [&](const CostSample& s, const Trajectory& t) {
    seen.push_back(s);
    all_valid = all_valid && ValidateTrajectory(w, t, &q.goal).ok() && t.cost_s() == s.cost_s;
  });
  ASSERT_EQ(r.outcome, Outcome::kExactSolution) << r.message;
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(all_valid);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_LT(seen[i].cost_s, seen[i - 1].cost_s);
  EXPECT_EQ(seen.back().cost_s, r.stats.cost_s);
  EXPECT_EQ(r.stats.cost_trace.size(), seen.size());
  ASSERT_TRUE(r.stats.first_solution_s.has_value());
  EXPECT_EQ(*r.stats.first_solution_s, seen.front().time_s);
}

TEST(ValidateTrajectory, RejectsTamperedTrajectories) {
  const PlanWorld& w = MapWorld();
  PlanQuery q = QueryFor("dirt_rand", MapProblems()[9], kLongBudgetMs, 5);
  q.max_iterations = 20000;
  q.stop_at_first_solution = true;
  const PlanResult r = Plan(w, Valid(w, q), nullptr, nullptr);
  ASSERT_EQ(r.outcome, Outcome::kExactSolution) << r.message;
  ASSERT_TRUE(ValidateTrajectory(w, r.trajectory, &q.goal).ok());
  Trajectory t = r.trajectory;
  t.states[1].x += 1e-9;
  EXPECT_EQ(ValidateTrajectory(w, t, nullptr).code(), absl::StatusCode::kInvalidArgument);
  t = r.trajectory;
  t.steps[0] += 1;
  EXPECT_FALSE(ValidateTrajectory(w, t, nullptr).ok());
  t = r.trajectory;
  t.controls[0].left = 5.0;
  EXPECT_FALSE(ValidateTrajectory(w, t, nullptr).ok());
  t = r.trajectory;
  t.controls.pop_back();
  EXPECT_FALSE(ValidateTrajectory(w, t, nullptr).ok());
  GoalSpec far = q.goal;
  far.x_m = r.trajectory.states.front().x;
  far.y_m = r.trajectory.states.front().y;
  EXPECT_FALSE(ValidateTrajectory(w, r.trajectory, &far).ok());
}

// London_1_512 has corridors narrower than the effective clearance: the generator must refuse
// every problem through them (it used to emit problems no planner solves).
TEST(Problems, NeverEmitsProblemsClosedByTheCheckersMargins) {
  auto bundle = lcplan::testing::BuildShippedBundle("London_1_512");
  ASSERT_TRUE(bundle.ok()) << bundle.status();
  PlanWorld w;
  w.bundle = *bundle;
  auto problems = GenerateProblems(w, 30, 1);
  ASSERT_TRUE(problems.ok()) << problems.status();
  const double needed = (*bundle)->radius_m() + std::sqrt(0.5) * (*bundle)->resolution_m();
  for (const Problem& p : *problems) {
    EXPECT_GE(p.bottleneck_clearance_m, needed) << "problem " << p.index;
    EXPECT_TRUE(lcplan::testing::ConnectedAtPoints((*bundle)->distance_field(), p.start.x,
                                                   p.start.y, p.goal.x_m, p.goal.y_m, needed))
        << "problem " << p.index;
  }
  // Without the check the same draws do include such problems (the map does have them).
  ProblemOptions unchecked;
  unchecked.clearance_margin_cells = -1e9;
  auto all = GenerateProblems(w, 60, 1, unchecked);
  ASSERT_TRUE(all.ok()) << all.status();
  EXPECT_TRUE(std::any_of(all->begin(), all->end(),
                          [&](const Problem& p) { return p.bottleneck_clearance_m < needed; }));
}

TEST(Problems, GeneratedProblemsMeetTheirContract) {
  const PlanWorld& w = MapWorld();
  const WorldChecker checker(w);
  const auto& problems = MapProblems();
  ASSERT_EQ(problems.size(), 20u);
  for (const Problem& p : problems) {
    EXPECT_GE(std::hypot(p.goal.x_m - p.start.x, p.goal.y_m - p.start.y), 10.0);
    EXPECT_TRUE(checker.DiscFree(p.start.x, p.start.y));
    EXPECT_TRUE(checker.DiscFree(p.goal.x_m, p.goal.y_m));
    EXPECT_TRUE(checker.SameComponent(p.start.x, p.start.y, p.goal.x_m, p.goal.y_m));
    EXPECT_GE(p.shortest_path_m, std::hypot(p.goal.x_m - p.start.x, p.goal.y_m - p.start.y) - 0.2);
    EXPECT_GT(p.lower_bound_s, 0.0);
    // Connected at the effective clearance (radius + half a cell diagonal), checked
    // independently: a 4-connected chain of cells whose every point the checker accepts.
    const double needed = checker.radius_m() + std::sqrt(0.5) * w.bundle->resolution_m();
    EXPECT_GE(p.bottleneck_clearance_m, needed);
    EXPECT_TRUE(lcplan::testing::ConnectedAtPoints(w.bundle->distance_field(), p.start.x, p.start.y,
                                                   p.goal.x_m, p.goal.y_m, needed));
  }
  ProblemOptions o;
  o.min_separation_m = 10.0;
  auto again = GenerateProblems(w, 20, 5, o);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ((*again)[7].start.x, problems[7].start.x);
  auto scen =
      map::LoadScenarios(std::string(LCPLAN_SOURCE_DIR) + "/data/maps/Berlin_0_256.map.scen");
  ASSERT_TRUE(scen.ok()) << scen.status();
  auto from_scen = ProblemsFromScenarios(w, *scen, 5, o);
  ASSERT_TRUE(from_scen.ok()) << from_scen.status();
  EXPECT_EQ(from_scen->size(), 5u);
}

// The planners the factory builds, against an independent list of the documented names: each is
// built with its defaults (MakePlanner), is named as listed, and carries every listed parameter
// that it declares to OMPL at its listed default, and at another value when one is given.
TEST(ListPlanners, NamesAndParametersMatchTheFactory) {
  const std::vector<std::string> documented(std::begin(kPlanners), std::end(kPlanners));
  std::vector<std::string> listed;
  for (const PlannerInfo& p : ListPlanners()) listed.push_back(p.name);
  std::vector<std::string> sorted_listed = listed, sorted_documented = documented;
  std::sort(sorted_listed.begin(), sorted_listed.end());
  std::sort(sorted_documented.begin(), sorted_documented.end());
  ASSERT_EQ(sorted_listed, sorted_documented);

  const PlanWorld& w = MapWorld();
  const WorldChecker checker(w);
  auto build = [&](const PlanQuery& q) {
    auto si = dynamics::MakeSpaceInformation(w.robot, checker.extent());
    absl::StatusOr<std::unique_ptr<PlannerAdapter>> made = MakePlanner(w, Valid(w, q), si);
    return made.ok() ? absl::StatusOr<ompl::base::PlannerPtr>((*made)->planner())
                     : absl::StatusOr<ompl::base::PlannerPtr>(made.status());
  };
  for (const PlannerInfo& p : ListPlanners()) {
    SCOPED_TRACE(p.name);
    const absl::StatusOr<ompl::base::PlannerPtr> built =
        build(QueryFor(p.name, MapProblems()[0], 100, 1));
    ASSERT_TRUE(built.ok()) << built.status();
    EXPECT_EQ((*built)->getName(), p.name);
    int declared = 0;
    for (const ParamInfo& param : p.params) {
      EXPECT_FALSE(param.type.empty()) << param.name;
      std::string value;
      if (!(*built)->params().getParam(param.name, value)) continue;  // not an OMPL parameter
      ++declared;
      double got = 0, want = 0;
      ASSERT_TRUE(absl::SimpleAtod(value, &got)) << param.name << "=" << value;
      ASSERT_TRUE(absl::SimpleAtod(param.default_value, &want)) << param.name;
      EXPECT_DOUBLE_EQ(got, want) << param.name << " built with its default";
      // Another value in range reaches the built planner too.
      const PlannerEntry* entry = FindPlannerEntry(p.name);
      ASSERT_NE(entry, nullptr);
      const auto spec = std::find_if(entry->params.begin(), entry->params.end(),
                                     [&](const ParamSpec& s) { return s.name == param.name; });
      ASSERT_NE(spec, entry->params.end());
      const double other = want == spec->hi ? spec->lo : spec->hi;
      PlanQuery q = QueryFor(p.name, MapProblems()[0], 100, 1);
      q.params[param.name] =
          spec->type == ParamSpec::Type::kBool ? (other != 0 ? "1" : "0") : absl::StrCat(other);
      const absl::StatusOr<ompl::base::PlannerPtr> changed = build(q);
      ASSERT_TRUE(changed.ok()) << changed.status();
      ASSERT_TRUE((*changed)->params().getParam(param.name, value));
      ASSERT_TRUE(absl::SimpleAtod(value, &got)) << param.name << "=" << value;
      EXPECT_DOUBLE_EQ(got, other) << param.name << " built with " << q.params[param.name];
    }
    EXPECT_GE(declared, 1) << "every planner declares at least one listed parameter to OMPL";
  }
  // A name the list does not have is refused, naming it.
  for (const PlannerInfo& p : ListPlanners()) {
    PlanQuery bad = QueryFor(p.name, MapProblems()[0], 100, 1);
    bad.params["no_such_param"] = "1";
    const absl::Status s = ValidateQuery(w, bad);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << p.name;
    EXPECT_NE(std::string(s.message()).find("no_such_param"), std::string::npos) << s;
  }
}

TEST(PlannerRegistry, ParsesTypedValuesWithDefaultsAndRangesStatedOnce) {
  for (const PlannerEntry& entry : PlannerRegistry()) {
    ASSERT_EQ(FindPlanner(entry.info.name), &entry.info);
    ASSERT_EQ(entry.info.params.size(), entry.params.size());
    // No value given: every parameter gets its listed default.
    absl::StatusOr<ParamValues> defaults = ParseParams(entry, {});
    ASSERT_TRUE(defaults.ok()) << defaults.status();
    for (std::size_t i = 0; i < entry.params.size(); ++i) {
      const ParamSpec& spec = entry.params[i];
      double listed = 0.0;
      ASSERT_TRUE(absl::SimpleAtod(entry.info.params[i].default_value, &listed));
      EXPECT_EQ(defaults->Double(spec.name), listed) << entry.info.name << "." << spec.name;
      if (spec.type == ParamSpec::Type::kBool) {
        EXPECT_TRUE(ParseParams(entry, {{spec.name, "true"}})->Bool(spec.name));
        EXPECT_FALSE(ParseParams(entry, {{spec.name, "0"}})->Bool(spec.name));
        EXPECT_FALSE(ParseParams(entry, {{spec.name, "2"}}).ok());
        continue;
      }
      // The range's ends are accepted, just outside them is refused, naming the parameter.
      EXPECT_EQ(ParseParams(entry, {{spec.name, absl::StrCat(spec.hi)}})->Double(spec.name),
                spec.hi);
      EXPECT_EQ(ParseParams(entry, {{spec.name, absl::StrCat(spec.lo)}})->Double(spec.name),
                spec.lo);
      const absl::StatusOr<ParamValues> above =
          ParseParams(entry, {{spec.name, absl::StrCat(spec.hi + 0.5)}});
      EXPECT_EQ(above.status().code(), absl::StatusCode::kInvalidArgument);
      EXPECT_NE(std::string(above.status().message()).find("params[" + spec.name + "]"),
                std::string::npos)
          << above.status();
      EXPECT_FALSE(ParseParams(entry, {{spec.name, "nan"}}).ok());
    }
  }
  // The medial weight's default is the vector fields' (one owner).
  const PlannerEntry* ma = FindPlannerEntry("dirt_ma");
  ASSERT_NE(ma, nullptr);
  EXPECT_EQ(ParseParams(*ma, {})->Double("medial_weight"), medial::VectorFieldOptions{}.w);
}

// A parameter is read through its declaration; a name no planner declares is a loud error, never
// a silent 0 (a misspelt key).
TEST(ParamValuesDeathTest, AnUndeclaredNameAbortsNamingIt) {
  const PlannerEntry* lc = FindPlannerEntry("dirt_lc");
  ASSERT_NE(lc, nullptr);
  const absl::StatusOr<ParamValues> values = ParseParams(*lc, {});
  ASSERT_TRUE(values.ok()) << values.status();
  EXPECT_EQ(values->Bool("use_pruning"), true);
  EXPECT_DEATH(values->Double("use_prunning"), "use_prunning");
  EXPECT_DEATH(values->Bool("medial_weight"), "medial_weight");  // dirt_ma's, not dirt_lc's
}

// DIRT's parameters are declared once (DirtFields): Dirt declares every one of them to OMPL with
// that declaration's range, and every DIRT parameter the registry lists is one of them or a
// planner-level option, with the listing's range.
TEST(DirtFields, OmplAndTheRegistryDeclareFromTheSameFields) {
  const PlanWorld& w = MapWorld();
  const WorldChecker checker(w);
  auto si = dynamics::MakeSpaceInformation(w.robot, checker.extent());
  absl::StatusOr<std::unique_ptr<PlannerAdapter>> made =
      MakePlanner(w, Valid(w, QueryFor("dirt_lc", MapProblems()[0], 100, 1)), si);
  ASSERT_TRUE(made.ok()) << made.status();
  const ompl::base::ParamSet& omplParams = (*made)->planner()->params();
  for (const ParamField<DirtParams>* f : DirtFields().all()) {
    ASSERT_TRUE(omplParams.hasParam(f->spec.name)) << f->spec.name;
    EXPECT_EQ(omplParams.getParams().at(f->spec.name)->getRangeSuggestion(), f->spec.range);
  }
  EXPECT_EQ(DirtFields().blossom.spec.range, absl::StrCat(kMinBlossom, ":", kMaxBlossom));
  const PlannerEntry* lc = FindPlannerEntry("dirt_lc");
  ASSERT_NE(lc, nullptr);
  for (const ParamSpec& listed : lc->params) {
    for (const ParamField<DirtParams>* f : DirtFields().all()) {
      if (f->spec.name == listed.name) {
        EXPECT_EQ(f->spec.range, listed.range) << listed.name;
      }
    }
  }
}

// A Termination that has already expired ends a plan before its first iteration: the same
// answer as the smallest budget a query can have (the old way of saying "no time").
TEST(Termination, AnExpiredOneEndsLikeTheSmallestBudget) {
  const PlanWorld& w = MapWorld();
  for (const char* planner : kPlanners) {
    SCOPED_TRACE(planner);
    const ValidQuery valid = Valid(w, QueryFor(planner, MapProblems()[1], 1e-6, 4));
    const PlanResult expired = Plan(w, valid, Termination::AfterMs(0.0), nullptr);
    const PlanResult smallest = Plan(w, valid, nullptr, nullptr);
    EXPECT_EQ(expired.outcome, smallest.outcome) << OutcomeName(expired.outcome);
    EXPECT_EQ(expired.outcome, Outcome::kNoSolution) << expired.message;
    EXPECT_EQ(expired.stats.iterations, 0u);
    EXPECT_EQ(smallest.stats.iterations, 0u);
    EXPECT_EQ(expired.stats.tree_size, smallest.stats.tree_size);
    EXPECT_TRUE(expired.trajectory.empty());
    EXPECT_TRUE(expired.stats.cost_trace.empty());
    EXPECT_EQ(expired.message, smallest.message);
  }
  // Never started: no deadline; cancelled at once, it ends as cancelled.
  const ValidQuery valid = Valid(w, QueryFor("dirt_rand", MapProblems()[1], 1000, 4));
  const PlanResult cancelled = Plan(w, valid, Termination([] { return true; }), nullptr);
  EXPECT_EQ(cancelled.outcome, Outcome::kCancelled);
  EXPECT_EQ(cancelled.stats.iterations, 0u);
}

}  // namespace
}  // namespace lcplan::plan
