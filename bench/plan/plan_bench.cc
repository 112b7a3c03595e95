// lcplan-plan-bench: runs planners on seeded (or .scen) problems of map bundles, core only (no
// server). One JSON line per run with --json; a summary per map and planner at the end (a JSON
// line with "summary" under --json, a table otherwise). --ompl-log writes OMPL's benchmark log
// format (one experiment per map) for ompl_benchmark_statistics / Planner Arena.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <ompl/base/PlannerStatus.h>
#include <ompl/util/Console.h>
#include <CLI/CLI.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/learn/controller.h"
#include "lcplan/plan/plan.h"
#include "lcplan/plan/problems.h"
#include "lcplan/stats/quantile.h"
#include "nlohmann/json.hpp"

namespace lcplan::plan {
namespace {

struct Args {
  std::string maps_dir = "data/maps";
  std::string maps = "Berlin_1_512";
  std::string model;
  std::string robot = "first_order";
  std::string planners = "dirt_rand,dirt_lc,dirt_ma,rrt_lc,sst,rrt";
  int blossom = 8;
  int problems = 10;
  int seeds = 3;
  std::uint64_t problem_seed = 1;
  double budget_ms = 2000.0;
  std::uint64_t max_iterations = 0;
  double min_separation_m = 20.0;
  bool scen = false;
  bool stop_at_first = false;
  int threads = 1;
  bool json = false;
  std::string ompl_log;
  std::string problems_yaml;  // write the problems here (an experiment config's list) and stop
  std::vector<std::string> params;  // key=value
};

struct Run {
  std::string map;
  std::string planner;
  Problem problem;
  std::uint64_t seed = 0;
  PlanResult result;
  bool valid = false;
};

using Json = nlohmann::ordered_json;

// One compact JSON line; NaN and infinities print as null, invalid UTF-8 as U+FFFD.
std::string JsonLine(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

template <typename T>
Json Opt(const std::optional<T>& v) {
  return v.has_value() ? Json(*v) : Json();
}

Json RunJson(const Args& a, const std::string& robot, const Run& r) {
  const PlanStats& s = r.result.stats;
  const bool solved = r.result.outcome == Outcome::kExactSolution;
  const double ips = s.elapsed_s > 0 ? s.iterations / s.elapsed_s : 0.0;
  Json j;
  j["map"] = r.map;
  j["robot"] = robot;
  j["planner"] = r.planner;
  j["blossom"] = a.blossom;
  j["problem"] = r.problem.index;
  j["seed"] = r.seed;
  j["budget_ms"] = a.budget_ms;
  j["solved"] = solved;
  j["outcome"] = OutcomeName(r.result.outcome);
  j["valid"] = r.valid;
  j["cost_s"] = solved ? Json(s.cost_s) : Json();
  j["first_solution_s"] = Opt(s.first_solution_s);
  j["first_solution_iteration"] = Opt(s.first_solution_iteration);
  j["first_solution_cost_s"] = s.cost_trace.empty() ? Json() : Json(s.cost_trace.front().cost_s);
  j["iterations"] = s.iterations;
  j["tree_size"] = s.tree_size;
  j["elapsed_s"] = s.elapsed_s;
  j["iterations_per_s"] = ips;
  j["improvements"] = s.cost_trace.size();
  // The anytime curve: [iteration, time_s, cost_s] of every improvement. With an iteration cap the
  // run is deterministic, so a longer run's curve also gives every shorter cap's cost.
  Json trace = Json::array();
  for (const CostSample& c : s.cost_trace) trace.push_back({c.iteration, c.time_s, c.cost_s});
  j["cost_trace"] = trace;
  j["goal_distance_m"] = s.goal_distance_m;
  j["straight_line_bound_s"] = s.straight_line_bound_s;
  j["lower_bound_s"] = r.problem.lower_bound_s;
  j["shortest_path_m"] = r.problem.shortest_path_m;
  j["bottleneck_clearance_m"] = r.problem.bottleneck_clearance_m;
  j["cost_over_lower_bound"] =
      solved && r.problem.lower_bound_s > 0 ? Json(s.cost_s / r.problem.lower_bound_s) : Json();
  return j;
}

struct Summary {
  int runs = 0, solved = 0;
  double median_cost_s, median_ratio_lb, median_first_s, median_first_it, iterations_per_s;
};

Summary Summarise(const std::vector<const Run*>& runs) {
  Summary s;
  std::vector<double> cost, ratio, first_s, first_it;
  double iterations = 0, elapsed = 0;
  for (const Run* r : runs) {
    ++s.runs;
    const PlanStats& st = r->result.stats;
    iterations += st.iterations;
    elapsed += st.elapsed_s;
    if (r->result.outcome != Outcome::kExactSolution) continue;
    ++s.solved;
    cost.push_back(st.cost_s);
    if (r->problem.lower_bound_s > 0) ratio.push_back(st.cost_s / r->problem.lower_bound_s);
    if (st.first_solution_s) first_s.push_back(*st.first_solution_s);
    if (st.first_solution_iteration) first_it.push_back(*st.first_solution_iteration);
  }
  s.median_cost_s = stats::Median(cost);
  s.median_ratio_lb = stats::Median(ratio);
  s.median_first_s = stats::Median(first_s);
  s.median_first_it = stats::Median(first_it);
  s.iterations_per_s = elapsed > 0 ? iterations / elapsed : 0;
  return s;
}

ompl::base::PlannerStatus::StatusType StatusOf(Outcome o) {
  using S = ompl::base::PlannerStatus;
  switch (o) {
    case Outcome::kExactSolution:
      return S::EXACT_SOLUTION;
    case Outcome::kApproximateSolution:
      return S::APPROXIMATE_SOLUTION;
    case Outcome::kNoSolution:
      return S::TIMEOUT;
    case Outcome::kStartInvalid:
      return S::INVALID_START;
    case Outcome::kGoalInvalid:
      return S::INVALID_GOAL;
    case Outcome::kCancelled:
      return S::ABORT;
  }
  return S::UNKNOWN;
}

// Writes one OMPL benchmark log (doc/markdown/benchmark.md, "The benchmark logfile format").
bool WriteOmplLog(const std::string& path, const Args& a, const std::string& robot,
                  const std::string& map, const std::vector<std::string>& planners,
                  const std::vector<Run>& runs, double total_s) {
  std::ofstream out(path);
  if (!out) return false;
  char host[256] = "unknown";
  gethostname(host, sizeof(host) - 1);
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  out << "OMPL version 1.5.2\n";
  out << "Experiment lcplan_" << map << "_" << robot << "\n";
  out << "3 experiment properties\n";
  out << "blossom INTEGER = " << a.blossom << "\n";
  out << "problems INTEGER = " << a.problems << "\n";
  out << "seeds INTEGER = " << a.seeds << "\n";
  out << "Running on " << host << "\n";
  out << "Starting at " << date << "\n";
  out << "<<<|\nlcplan-plan-bench map " << map << " robot " << robot << " budget_ms " << a.budget_ms
      << " blossom " << a.blossom << "\n|>>>\n";
  out << "<<<|\n" << std::thread::hardware_concurrency() << " hardware threads\n|>>>\n";
  out << a.problem_seed << " is the random seed\n";
  out << a.budget_ms / 1000.0 << " seconds per run\n";
  out << "4096 MB per run\n";
  out << a.problems * a.seeds << " runs per planner\n";
  out << total_s << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (int i = 0; i < ompl::base::PlannerStatus::TYPE_COUNT; ++i) {
    out << '|'
        << ompl::base::PlannerStatus(static_cast<ompl::base::PlannerStatus::StatusType>(i))
               .asString();
  }
  out << "\n" << planners.size() << " planners\n";
  for (const std::string& p : planners) {
    std::vector<const Run*> mine;
    for (const Run& r : runs) {
      if (r.planner == p && r.map == map) mine.push_back(&r);
    }
    out << p << "\n1 common properties\nblossom = " << a.blossom << "\n";
    static const char* const kProps[] = {"approximate solution BOOLEAN",
                                         "correct solution BOOLEAN",
                                         "first solution iterations INTEGER",
                                         "first solution time REAL",
                                         "graph states INTEGER",
                                         "iterations INTEGER",
                                         "lower bound REAL",
                                         "problem INTEGER",
                                         "seed INTEGER",
                                         "solution difference REAL",
                                         "solution length REAL",
                                         "solution segments INTEGER",
                                         "solved BOOLEAN",
                                         "status ENUM",
                                         "time REAL"};
    out << std::size(kProps) << " properties for each run\n";
    for (const char* name : kProps) out << name << "\n";
    out << mine.size() << " runs\n";
    for (const Run* r : mine) {
      const PlanStats& s = r->result.stats;
      const bool exact = r->result.outcome == Outcome::kExactSolution;
      const bool approx = r->result.outcome == Outcome::kApproximateSolution;
      const bool has = !r->result.trajectory.empty();
      out << (approx ? 1 : 0) << "; " << (has ? (r->valid ? "1" : "0") : "") << "; "
          << (s.first_solution_iteration ? absl::StrCat(*s.first_solution_iteration) : "") << "; "
          << (s.first_solution_s ? absl::StrCat(*s.first_solution_s) : "") << "; " << s.tree_size
          << "; " << s.iterations << "; " << r->problem.lower_bound_s << "; " << r->problem.index
          << "; " << r->seed << "; " << (has ? s.goal_distance_m : 0.0) << "; "
          << (has ? absl::StrCat(s.cost_s) : "") << "; " << r->result.trajectory.controls.size()
          << "; " << (exact ? 1 : 0) << "; " << static_cast<int>(StatusOf(r->result.outcome))
          << "; " << s.elapsed_s << "; \n";
    }
    out << "2 progress properties for each run\nbest cost REAL\ntime REAL\n";
    out << mine.size() << " runs\n";
    for (const Run* r : mine) {
      for (const CostSample& c : r->result.stats.cost_trace) {
        out << c.cost_s << "," << c.time_s << ",;";
      }
      out << "\n";
    }
    out << ".\n";
  }
  return static_cast<bool>(out);
}

// The problems as the `problems:` mapping of an `lcplan experiment` config (map -> list), with the
// generator's arguments in a comment so that the list can be reproduced.
bool WriteProblemsYaml(const std::string& path, const Args& a, const std::string& robot,
                       const std::vector<std::string>& maps,
                       const std::map<std::string, std::vector<Problem>>& lists) {
  std::ofstream out(path);
  if (!out) return false;
  out.precision(17);
  out << "# lcplan-plan-bench --problems-yaml: robot " << robot << ", problem seed "
      << a.problem_seed << ", min separation " << a.min_separation_m << " m, "
      << (a.scen ? "from NAME.map.scen" : "generated") << "\n";
  out << "problems:\n";
  for (const std::string& m : maps) {
    out << "  " << m << ":\n";
    for (const Problem& p : lists.at(m)) {
      out << "    - {start: [" << p.start.x << ", " << p.start.y << ", " << p.start.theta
          << "], goal: [" << p.goal.x_m << ", " << p.goal.y_m
          << "], tolerance_m: " << p.goal.tolerance_m << ", lower_bound_s: " << p.lower_bound_s
          << ", bottleneck_clearance_m: " << p.bottleneck_clearance_m << "}\n";
    }
  }
  return static_cast<bool>(out);
}

absl::StatusOr<std::shared_ptr<const bundle::Bundle>> LoadMap(const std::string& dir,
                                                              const std::string& name) {
  const std::string bundle = absl::StrCat(dir, "/", name, ".lcmap");
  if (std::filesystem::exists(bundle)) return bundle::LoadBundle(bundle);
  const std::string text = absl::StrCat(dir, "/", name, ".map");
  absl::StatusOr<map::GridMap> grid = map::LoadMovingAiMap(text);
  if (!grid.ok()) {
    return absl::NotFoundError(
        absl::StrCat("neither ", bundle, " nor a readable ", text, ": ", grid.status().message()));
  }
  return bundle::Bundle::Build(*std::move(grid), bundle::BundleOptions{});
}

int Main(int argc, char** argv) {
  Args a;
  CLI::App app{"lcplan-plan-bench: planners on map problems (core only)"};
  app.add_option("--maps", a.maps_dir, "directory of NAME.lcmap bundles or NAME.map files");
  app.add_option("--map", a.maps, "map names, comma separated (e.g. Berlin_1_512,Boston_1_512)");
  app.add_option("--model", a.model, "controller model (.lcm); fixes the robot");
  app.add_option("--robot", a.robot, "first_order | second_order (without --model)");
  app.add_option("--planners", a.planners, "planners, comma separated");
  app.add_option("--blossom", a.blossom, "blossom size / rrt k (1..64)");
  app.add_option("--problems", a.problems, "problems per map");
  app.add_option("--seeds", a.seeds, "planner seeds per problem (1..S)");
  app.add_option("--problem-seed", a.problem_seed, "seed of the problem generator");
  app.add_option("--budget-ms", a.budget_ms, "time budget per run, ms");
  app.add_option("--max-iterations", a.max_iterations, "iteration cap per run (0 = none)");
  app.add_option("--min-separation-m", a.min_separation_m, "start-goal distance, metres");
  app.add_flag("--scen", a.scen, "take problems from NAME.map.scen instead of generating them");
  app.add_flag("--stop-at-first", a.stop_at_first, "stop each run at its first solution");
  app.add_option("--threads", a.threads, "runs in parallel (each planner is single-threaded)");
  app.add_option("--param", a.params, "planner parameter key=value (repeatable)");
  app.add_flag("--json", a.json, "one JSON line per run, then one summary line");
  app.add_option("--ompl-log", a.ompl_log, "write OMPL benchmark log(s) to this file");
  app.add_option("--problems-yaml", a.problems_yaml,
                 "write the problems as an experiment config's `problems:` list and exit");
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  PlanWorld base;
  std::shared_ptr<const learn::Controller> controller;
  if (!a.model.empty()) {
    auto c = learn::Controller::Load(a.model);
    if (!c.ok()) {
      std::fprintf(stderr, "error: %s\n", std::string(c.status().message()).c_str());
      return 1;
    }
    controller = *c;
    base.robot = controller->robot();
  } else if (a.robot == "second_order") {
    base.robot = dynamics::Robot(dynamics::SecondOrderParams{});
  } else if (a.robot != "first_order") {
    std::fprintf(stderr, "error: --robot must be first_order or second_order\n");
    return 1;
  }
  base.controller = controller;
  const std::string robot(dynamics::SystemName(base.robot.system()));
  const std::vector<std::string> maps = absl::StrSplit(a.maps, ',', absl::SkipEmpty());
  const std::vector<std::string> planners = absl::StrSplit(a.planners, ',', absl::SkipEmpty());

  // Build the run list.
  std::vector<Run> runs;
  std::map<std::string, PlanWorld> worlds;
  std::map<std::string, std::vector<Problem>> problem_lists;
  for (const std::string& name : maps) {
    auto bundle = LoadMap(a.maps_dir, name);
    if (!bundle.ok()) {
      std::fprintf(stderr, "error: %s\n", std::string(bundle.status().message()).c_str());
      return 1;
    }
    PlanWorld w = base;
    w.bundle = *bundle;
    ProblemOptions po;
    po.min_separation_m = a.min_separation_m;
    absl::StatusOr<std::vector<Problem>> problems;
    if (a.scen) {
      auto entries = map::LoadScenarios(absl::StrCat(a.maps_dir, "/", name, ".map.scen"));
      if (!entries.ok()) {
        std::fprintf(stderr, "error: %s\n", std::string(entries.status().message()).c_str());
        return 1;
      }
      problems = ProblemsFromScenarios(w, *entries, a.problems, po);
    } else {
      problems = GenerateProblems(w, a.problems, a.problem_seed, po);
    }
    if (!problems.ok()) {
      std::fprintf(stderr, "error: %s: %s\n", name.c_str(),
                   std::string(problems.status().message()).c_str());
      return 1;
    }
    worlds[name] = w;
    problem_lists[name] = *problems;
    for (const Problem& p : *problems) {
      for (int s = 1; s <= a.seeds; ++s) {
        for (const std::string& planner : planners) {
          Run r;
          r.map = name;
          r.planner = planner;
          r.problem = p;
          r.seed = static_cast<std::uint64_t>(s);
          runs.push_back(std::move(r));
        }
      }
    }
  }
  if (!a.problems_yaml.empty()) {
    if (!WriteProblemsYaml(a.problems_yaml, a, robot, maps, problem_lists)) {
      std::fprintf(stderr, "error: cannot write %s\n", a.problems_yaml.c_str());
      return 1;
    }
    return 0;
  }
  // Validate every query before spending time.
  std::map<std::string, std::string> params;
  for (const std::string& kv : a.params) {
    std::pair<std::string, std::string> p = absl::StrSplit(kv, absl::MaxSplits('=', 1));
    params[p.first] = p.second;
  }
  auto make_query = [&](const Run& r) {
    PlanQuery q;
    q.planner = r.planner;
    q.blossom = a.blossom;
    q.start = r.problem.start;
    q.goal = r.problem.goal;
    q.budget_ms = a.budget_ms;
    q.max_iterations = a.max_iterations;
    q.seed = r.seed;
    q.stop_at_first_solution = a.stop_at_first;
    for (const auto& [k, v] : params) {
      const PlannerInfo* info = FindPlanner(r.planner);
      if (info == nullptr) continue;
      for (const ParamInfo& pinfo : info->params) {
        if (pinfo.name == k) q.params[k] = v;
      }
    }
    return q;
  };
  std::vector<ValidQuery> queries;  // queries[i] is runs[i]'s
  queries.reserve(runs.size());
  for (const Run& r : runs) {
    absl::StatusOr<ValidQuery> q = ValidQuery::Create(worlds[r.map], make_query(r));
    if (!q.ok()) {
      std::fprintf(stderr, "error: %s / %s: %s\n", r.map.c_str(), r.planner.c_str(),
                   std::string(q.status().message()).c_str());
      return 1;
    }
    queries.push_back(*std::move(q));
  }

  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex out_mu;
  const bool tty = isatty(2) == 1;
  auto worker = [&] {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      Run& r = runs[i];
      const PlanWorld& w = worlds[r.map];
      const PlanQuery& q = queries[i].query();
      r.result = Plan(w, queries[i], nullptr, nullptr);
      r.valid = !r.result.trajectory.empty() &&
                ValidateTrajectory(w, r.result.trajectory,
                                   r.result.outcome == Outcome::kExactSolution ? &q.goal : nullptr)
                    .ok();
      std::lock_guard<std::mutex> lock(out_mu);
      ++done;
      if (a.json) std::printf("%s\n", JsonLine(RunJson(a, robot, r)).c_str());
      std::fflush(stdout);
      if (tty) {
        std::fprintf(stderr, "\r%zu/%zu runs\033[K", done.load(), runs.size());
        std::fflush(stderr);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, a.threads); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (tty) std::fprintf(stderr, "\n");
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Json summary_json = Json::array();
  if (!a.json) {
    std::printf("%-14s %-10s %6s %10s %8s %9s %10s %10s\n", "map", "planner", "solved",
                "med_cost_s", "cost/lb", "first_s", "first_it", "it/s");
  }
  for (const std::string& m : maps) {
    for (const std::string& p : planners) {
      std::vector<const Run*> mine;
      for (const Run& r : runs) {
        if (r.map == m && r.planner == p) mine.push_back(&r);
      }
      const Summary s = Summarise(mine);
      if (a.json) {
        Json j;
        j["map"] = m;
        j["planner"] = p;
        j["runs"] = s.runs;
        j["solved"] = s.solved;
        j["median_cost_s"] = s.median_cost_s;
        j["median_cost_over_lower_bound"] = s.median_ratio_lb;
        j["median_first_solution_s"] = s.median_first_s;
        j["median_first_solution_iteration"] = s.median_first_it;
        j["iterations_per_s"] = s.iterations_per_s;
        summary_json.push_back(std::move(j));
      } else {
        std::printf("%-14s %-10s %3d/%-3d %10.2f %8.2f %9.3f %10.0f %10.0f\n", m.c_str(), p.c_str(),
                    s.solved, s.runs, s.median_cost_s, s.median_ratio_lb, s.median_first_s,
                    s.median_first_it, s.iterations_per_s);
      }
    }
  }
  if (a.json) {
    Json j;
    j["summary"] = std::move(summary_json);
    j["robot"] = robot;
    j["total_s"] = total_s;
    std::printf("%s\n", JsonLine(j).c_str());
  }
  if (!a.ompl_log.empty()) {
    for (const std::string& m : maps) {
      std::string path = a.ompl_log;
      if (maps.size() > 1) {
        const std::filesystem::path p(a.ompl_log);
        path = (p.parent_path() / (p.stem().string() + "_" + m + p.extension().string())).string();
      }
      if (!WriteOmplLog(path, a, robot, m, planners, runs, total_s)) {
        std::fprintf(stderr, "error: cannot write %s\n", path.c_str());
        return 1;
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace lcplan::plan

int main(int argc, char** argv) { return lcplan::plan::Main(argc, argv); }
