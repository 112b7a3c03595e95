#include "client/experiment/aggregate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>

#include "client/experiment/ompl_log.h"
#include "lcplan/stats/quantile.h"

namespace lcplan::client::experiment {
namespace {

using Json = nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Number(const Json& j, double fallback = 0.0) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return kInf;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    return end != s.c_str() ? v : fallback;
  }
  return fallback;
}

std::string ProblemKey(const RunRecord& r) {
  return r.robot + "/" + r.map + "/" + std::to_string(r.problem);
}

// The type-7 quantile of an ascending sample that may end in +infinity.
double QuantileWithInf(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double h = (sorted.size() - 1) * q;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const double frac = h - lo;
  if (std::isinf(sorted[lo])) return kInf;
  if (frac == 0.0 || lo + 1 >= sorted.size()) return sorted[lo];
  if (std::isinf(sorted[lo + 1])) return kInf;
  return sorted[lo] + frac * (sorted[lo + 1] - sorted[lo]);
}

std::vector<double> LogGrid(double lo, double hi, int n) {
  std::vector<double> g;
  if (!(hi > lo)) hi = lo * 10;
  for (int i = 0; i < n; ++i) g.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  return g;
}

// The run's best cost at or before `limit` along trace component `axis` (0 time, 1 iteration).
double CostBy(const RunRecord& r, int axis, double limit) {
  double best = kInf;
  for (const auto& c : r.cost_trace) {
    if (c[axis] <= limit) best = std::min(best, c[2]);
  }
  return best;
}

std::string Fmt(double v, int digits = 3) {
  if (std::isnan(v)) return "–";
  if (std::isinf(v)) return "∞";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}

// Where a planner sorts in reports: the paper's three DIRT variants, then the baselines.
int PlannerRank(const std::string& planner) {
  static const char* const kOrder[] = {"dirt_rand", "dirt_lc", "dirt_ma", "sst", "rrt", "rrt_lc"};
  for (int i = 0; i < static_cast<int>(std::size(kOrder)); ++i) {
    if (planner == kOrder[i]) return i;
  }
  return static_cast<int>(std::size(kOrder));
}

// The robot's groups, ordered by planner (PlannerRank, then name) and blossom size.
std::vector<std::string> Groups(const std::vector<RunRecord>& records, const std::string& robot) {
  std::vector<std::tuple<int, std::string, uint32_t>> keys;
  for (const RunRecord& r : records) {
    if (r.robot != robot) continue;
    const auto key = std::make_tuple(PlannerRank(r.planner), r.planner, r.blossom);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::string> groups;
  for (const auto& [rank, planner, blossom] : keys)
    groups.push_back(PlannerLabel(planner, blossom));
  return groups;
}

Json FiniteOrNull(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? Json(x) : Json(nullptr));
  return a;
}

}  // namespace

std::vector<RunRecord> RecordsFromJson(const std::vector<Json>& lines) {
  std::vector<RunRecord> out;
  for (const Json& j : lines) {
    RunRecord r;
    r.robot = j.value("robot", "");
    r.map = j.value("map", "");
    r.planner = j.value("planner", "");
    r.blossom = j.value("blossom", 0u);
    r.group = PlannerLabel(r.planner, r.blossom);
    r.problem = j.value("problem", 0);
    r.seed = j.value("seed", uint64_t{0});
    r.solved = j.value("solved", false);
    r.cost_s = Number(j["cost_s"], kInf);
    r.first_solution_s = Number(j["first_solution_s"], kInf);
    r.first_solution_iteration = Number(j["first_solution_iteration"], kInf);
    r.first_solution_cost_s = Number(j["first_solution_cost_s"], kInf);
    r.iterations = Number(j["iterations"]);
    r.elapsed_s = Number(j["elapsed_s"]);
    r.lower_bound_s = Number(j["lower_bound_s"]);
    r.bottleneck_clearance_m = Number(j["bottleneck_clearance_m"], -1.0);
    if (j.contains("cost_trace") && j["cost_trace"].is_array()) {
      for (const Json& c : j["cost_trace"]) {
        r.cost_trace.push_back({Number(c[0]), Number(c[1]), Number(c[2])});
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::map<std::string, ProblemScale> Normalise(std::vector<RunRecord>* records) {
  std::map<std::string, ProblemScale> scales;
  for (const RunRecord& r : *records) {
    ProblemScale& s = scales[ProblemKey(r)];
    if (!r.solved) continue;
    s.best_cost_s = s.best_cost_s > 0 ? std::min(s.best_cost_s, r.cost_s) : r.cost_s;
    s.time_scale_s = std::max(s.time_scale_s, r.first_solution_s);
    s.iteration_scale = std::max(s.iteration_scale, r.first_solution_iteration);
  }
  for (RunRecord& r : *records) {
    const ProblemScale& s = scales[ProblemKey(r)];
    const bool ok = r.solved && s.best_cost_s > 0;
    r.norm_cost = ok ? r.cost_s / s.best_cost_s : kInf;
    r.norm_first_cost = ok ? r.first_solution_cost_s / s.best_cost_s : kInf;
    r.norm_first_time = ok && s.time_scale_s > 0 ? r.first_solution_s / s.time_scale_s : kInf;
    r.norm_first_iteration =
        ok && s.iteration_scale > 0 ? r.first_solution_iteration / s.iteration_scale : kInf;
  }
  return scales;
}

std::vector<GroupSummary> Summarise(const std::vector<RunRecord>& records,
                                    const std::string& robot) {
  std::vector<GroupSummary> out;
  for (const std::string& g : Groups(records, robot)) {
    GroupSummary s;
    s.group = g;
    std::vector<double> cost, first_cost, first_s, first_it, lb, narrow_lb, open_lb;
    for (const RunRecord& r : records) {
      if (r.robot != robot || r.group != g) continue;
      ++s.runs;
      const bool narrow =
          r.bottleneck_clearance_m >= 0 && r.bottleneck_clearance_m < kNarrowClearanceM;
      const bool open = r.bottleneck_clearance_m >= kNarrowClearanceM;
      s.narrow_runs += narrow;
      s.open_runs += open;
      if (!r.solved) continue;
      ++s.solved;
      s.narrow_solved += narrow;
      s.open_solved += open;
      cost.push_back(r.norm_cost);
      first_cost.push_back(r.norm_first_cost);
      first_s.push_back(r.first_solution_s);
      first_it.push_back(r.first_solution_iteration);
      if (r.lower_bound_s > 0) {
        const double ratio = r.cost_s / r.lower_bound_s;
        lb.push_back(ratio);
        if (narrow) narrow_lb.push_back(ratio);
        if (open) open_lb.push_back(ratio);
      }
    }
    s.median_norm_cost = stats::Median(cost);
    s.median_norm_first_cost = stats::Median(first_cost);
    s.median_first_solution_s = stats::Median(first_s);
    s.median_first_solution_iteration = stats::Median(first_it);
    s.median_cost_over_lower_bound = stats::Median(lb);
    s.narrow_median_cost_over_lb = stats::Median(narrow_lb);
    s.open_median_cost_over_lb = stats::Median(open_lb);
    out.push_back(s);
  }
  return out;
}

Curves ComputeCurves(const std::vector<RunRecord>& records, const std::string& robot,
                     const std::map<std::string, ProblemScale>& scales) {
  Curves c;
  double time_hi = 1.0, it_hi = 1.0;
  for (const RunRecord& r : records) {
    if (r.robot != robot) continue;
    const ProblemScale& s = scales.at(ProblemKey(r));
    if (s.time_scale_s > 0) time_hi = std::max(time_hi, r.elapsed_s / s.time_scale_s);
    if (s.iteration_scale > 0) it_hi = std::max(it_hi, r.iterations / s.iteration_scale);
  }
  c.time_grid = LogGrid(1e-2, std::min(time_hi, 1e4), kCurvePoints);
  c.iteration_grid = LogGrid(1e-2, std::min(it_hi, 1e4), kCurvePoints);
  for (const std::string& g : Groups(records, robot)) {
    for (int axis = 0; axis < 2; ++axis) {
      const std::vector<double>& grid = axis == 0 ? c.time_grid : c.iteration_grid;
      Curve& curve = (axis == 0 ? c.vs_time : c.vs_iterations)[g];
      for (double x : grid) {
        std::vector<double> values;
        int solved = 0;
        for (const RunRecord& r : records) {
          if (r.robot != robot || r.group != g) continue;
          const ProblemScale& s = scales.at(ProblemKey(r));
          const double scale = axis == 0 ? s.time_scale_s : s.iteration_scale;
          const double cost =
              scale > 0 && s.best_cost_s > 0 ? CostBy(r, axis, x * scale) / s.best_cost_s : kInf;
          values.push_back(cost);
          const double first = axis == 0 ? r.norm_first_time : r.norm_first_iteration;
          solved += r.solved && first <= x;
        }
        std::sort(values.begin(), values.end());
        curve.median.push_back(QuantileWithInf(values, 0.5));
        curve.q1.push_back(QuantileWithInf(values, 0.25));
        curve.q3.push_back(QuantileWithInf(values, 0.75));
        curve.solved_share.push_back(values.empty() ? 0.0
                                                    : static_cast<double>(solved) / values.size());
      }
    }
  }
  return c;
}

Paired PairedRatio(const std::vector<RunRecord>& records, const std::string& robot,
                   const std::string& group_a, const std::string& group_b) {
  std::map<std::string, const RunRecord*> b_runs;
  for (const RunRecord& r : records) {
    if (r.robot == robot && r.group == group_b && r.solved) {
      b_runs[r.map + "/" + std::to_string(r.problem) + "/" + std::to_string(r.seed)] = &r;
    }
  }
  std::vector<double> cost, first_cost, first_time, first_it;
  for (const RunRecord& a : records) {
    if (a.robot != robot || a.group != group_a || !a.solved) continue;
    auto it = b_runs.find(a.map + "/" + std::to_string(a.problem) + "/" + std::to_string(a.seed));
    if (it == b_runs.end()) continue;
    const RunRecord& b = *it->second;
    cost.push_back(a.cost_s / b.cost_s);
    first_cost.push_back(a.first_solution_cost_s / b.first_solution_cost_s);
    first_time.push_back(a.first_solution_s / b.first_solution_s);
    first_it.push_back(a.first_solution_iteration / b.first_solution_iteration);
  }
  Paired p;
  p.pairs = static_cast<int>(cost.size());
  p.cost = stats::Median(cost);
  p.first_cost = stats::Median(first_cost);
  p.first_time = stats::Median(first_time);
  p.first_iteration = stats::Median(first_it);
  return p;
}

std::string MarkdownTables(const std::vector<RunRecord>& records, const std::string& robot) {
  std::ostringstream out;
  const std::vector<GroupSummary> groups = Summarise(records, robot);
  out << "| planner | solved | median norm. cost | median norm. first cost | median first sol. (s)"
         " | median first sol. (it) | median cost / LB |\n|---|---|---|---|---|---|---|\n";
  for (const GroupSummary& g : groups) {
    out << "| " << g.group << " | " << g.solved << "/" << g.runs << " | " << Fmt(g.median_norm_cost)
        << " | " << Fmt(g.median_norm_first_cost) << " | " << Fmt(g.median_first_solution_s)
        << " | " << Fmt(g.median_first_solution_iteration, 0) << " | "
        << Fmt(g.median_cost_over_lower_bound) << " |\n";
  }
  out << "\nNarrow (bottleneck clearance < " << kNarrowClearanceM
      << " m) and open problems:\n\n| planner | narrow solved | narrow cost / LB | open solved |"
         " open cost / LB |\n|---|---|---|---|---|\n";
  for (const GroupSummary& g : groups) {
    out << "| " << g.group << " | " << g.narrow_solved << "/" << g.narrow_runs << " | "
        << Fmt(g.narrow_median_cost_over_lb) << " | " << g.open_solved << "/" << g.open_runs
        << " | " << Fmt(g.open_median_cost_over_lb) << " |\n";
  }
  std::set<uint32_t> blossoms;
  for (const RunRecord& r : records) {
    if (r.robot == robot && r.planner.rfind("dirt_", 0) == 0) blossoms.insert(r.blossom);
  }
  out << "\nPaired medians (same map, problem and seed, both solved): ratio of cost, first-solution"
         " cost, time and iterations\n\n| pair | pairs | cost | first cost | first time |"
         " first iterations |\n|---|---|---|---|---|---|\n";
  for (uint32_t b : blossoms) {
    const std::pair<const char*, const char*> pairs[] = {
        {"dirt_lc", "dirt_rand"}, {"dirt_ma", "dirt_rand"}, {"dirt_ma", "dirt_lc"}};
    for (const auto& [a, c] : pairs) {
      const std::string ga = PlannerLabel(a, b), gb = PlannerLabel(c, b);
      const Paired p = PairedRatio(records, robot, ga, gb);
      if (p.pairs == 0) continue;
      out << "| " << ga << " / " << gb << " | " << p.pairs << " | " << Fmt(p.cost) << " | "
          << Fmt(p.first_cost) << " | " << Fmt(p.first_time) << " | " << Fmt(p.first_iteration)
          << " |\n";
    }
  }
  return out.str();
}

nlohmann::json CurvesJson(const Curves& c) {
  Json j;
  j["time_grid"] = c.time_grid;
  j["iteration_grid"] = c.iteration_grid;
  auto put = [&j](const char* name, const std::map<std::string, Curve>& curves) {
    Json groups = Json::object();
    for (const auto& [g, curve] : curves) {
      groups[g] = {{"median", FiniteOrNull(curve.median)},
                   {"q1", FiniteOrNull(curve.q1)},
                   {"q3", FiniteOrNull(curve.q3)},
                   {"solved_share", curve.solved_share}};
    }
    j[name] = groups;
  };
  put("vs_time", c.vs_time);
  put("vs_iterations", c.vs_iterations);
  return j;
}

}  // namespace lcplan::client::experiment
