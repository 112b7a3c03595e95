#include "client/requests.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace lcplan::client {

absl::StatusOr<std::vector<double>> ParseNumbers(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0') {
      return absl::InvalidArgumentError(what + ": \"" + item +
                                        "\" is not a number (expected a comma-separated list)");
    }
    out.push_back(v);
  }
  if (out.empty()) return absl::InvalidArgumentError(what + " is empty");
  return out;
}

namespace {

// --param name=value into planner_params.
absl::Status AddPlannerParams(const std::vector<std::string>& params, v1::PlanRequest* request) {
  for (const std::string& p : params) {
    const size_t eq = p.find('=');
    if (eq == std::string::npos || eq == 0) {
      return absl::InvalidArgumentError("--param \"" + p + "\" is not name=value");
    }
    (*request->mutable_planner_params())[p.substr(0, eq)] = p.substr(eq + 1);
  }
  return absl::OkStatus();
}

// --start and --goal (with --tolerance-m) into start and goal.
absl::Status SetStartAndGoal(const PlanFlags& flags, v1::PlanRequest* request) {
  absl::StatusOr<std::vector<double>> start = ParseNumbers(flags.start, "--start");
  if (!start.ok()) return start.status();
  absl::StatusOr<std::vector<double>> goal = ParseNumbers(flags.goal, "--goal");
  if (!goal.ok()) return goal.status();
  for (double v : *start) request->mutable_start()->add_values(v);
  if (goal->size() < 2 || goal->size() > 3) {
    return absl::InvalidArgumentError("--goal takes x,y or x,y,theta");
  }
  v1::Goal* g = request->mutable_goal();
  g->set_x_m((*goal)[0]);
  g->set_y_m((*goal)[1]);
  if (goal->size() == 3) g->set_theta_rad((*goal)[2]);
  g->set_tolerance_m(flags.tolerance_m);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<v1::PlanRequest> BuildPlanRequest(const PlanFlags& flags) {
  v1::PlanRequest request;
  request.set_request_id(flags.request_id);
  request.set_map(flags.map);
  request.set_model(flags.model);
  request.set_planner(flags.planner);
  request.set_blossom(flags.blossom);
  if (absl::Status s = AddPlannerParams(flags.params, &request); !s.ok()) return s;
  if (absl::Status s = SetStartAndGoal(flags, &request); !s.ok()) return s;
  request.set_budget_ms(flags.budget_ms);
  request.set_max_iterations(flags.max_iterations);
  if (flags.seed) request.set_seed(*flags.seed);
  request.set_stop_at_first_solution(flags.stop_at_first_solution);
  request.set_target_cost_ratio(flags.target_cost_ratio);
  request.set_sample_period_s(flags.sample_period_s);
  return request;
}

const char* StatusCodeName(grpc::StatusCode code) {
  static constexpr const char* kNames[] = {"OK",
                                           "CANCELLED",
                                           "UNKNOWN",
                                           "INVALID_ARGUMENT",
                                           "DEADLINE_EXCEEDED",
                                           "NOT_FOUND",
                                           "ALREADY_EXISTS",
                                           "PERMISSION_DENIED",
                                           "RESOURCE_EXHAUSTED",
                                           "FAILED_PRECONDITION",
                                           "ABORTED",
                                           "OUT_OF_RANGE",
                                           "UNIMPLEMENTED",
                                           "INTERNAL",
                                           "UNAVAILABLE",
                                           "DATA_LOSS",
                                           "UNAUTHENTICATED"};
  const int i = static_cast<int>(code);
  return i >= 0 && i < 17 ? kNames[i] : "UNKNOWN";
}

std::string StatusLine(const grpc::Status& status) {
  std::string line = StatusCodeName(status.error_code());
  if (!status.error_message().empty()) line += ": " + status.error_message();
  for (char& c : line) {
    if (c == '\n') c = ' ';
  }
  return line;
}

std::string OutcomeShortName(v1::Outcome outcome) {
  std::string name = v1::Outcome_Name(outcome);
  if (name.rfind("OUTCOME_", 0) == 0) name = name.substr(8);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

std::string FormatSeconds(double seconds) {
  if (!std::isfinite(seconds)) return "-";
  char out[64];
  const double a = std::abs(seconds);
  // The thresholds sit where 3 significant digits round up to the next unit (no "1e+03").
  if (a >= 99.95) {
    std::snprintf(out, sizeof(out), "%.0f s", seconds);
  } else if (a >= 0.9995) {
    std::snprintf(out, sizeof(out), "%.3g s", seconds);
  } else if (a >= 0.9995e-3) {
    std::snprintf(out, sizeof(out), "%.3g ms", seconds * 1e3);
  } else {
    std::snprintf(out, sizeof(out), "%.3f ms", seconds * 1e3);
  }
  return out;
}

std::string SamplesTable(const v1::Trajectory& trajectory, const std::vector<std::string>& names,
                         SamplesFormat format) {
  const bool csv = format == SamplesFormat::kCsv;
  if (csv && trajectory.samples_size() == 0) return "";
  const std::string separator = csv ? "," : " ";
  std::string out = csv ? "time_s" : "samples: time_s";
  for (const std::string& n : names) out += separator + n;
  char number[32];
  for (const v1::TimedState& t : trajectory.samples()) {
    std::snprintf(number, sizeof(number), csv ? "\n%.17g" : "\n  %.3f", t.time_s());
    out += number;
    for (double v : t.state().values()) {
      std::snprintf(number, sizeof(number), csv ? ",%.17g" : " %.4f", v);
      out += number;
    }
  }
  if (csv) out += "\n";
  return out;
}

std::string PlanSummary(const v1::PlanResponse& r) {
  const v1::PlanStatistics& st = r.statistics();
  char buf[512];
  std::snprintf(
      buf, sizeof(buf),
      "%s: cost %.1f s, %zu controls, %llu iterations, tree %llu, first solution %s, "
      "goal distance %.2f m, planned %.0f of %.0f ms (seed %llu)",
      OutcomeShortName(r.outcome()).c_str(), st.cost_s(),
      static_cast<size_t>(r.trajectory().controls_size()),
      static_cast<unsigned long long>(st.iterations()),
      static_cast<unsigned long long>(st.tree_size()),
      st.has_first_solution_s()
          ? (std::to_string(static_cast<int>(st.first_solution_s() * 1000)) + " ms").c_str()
          : "none",
      st.goal_distance_m(), st.elapsed_s() * 1e3, st.effective_budget_ms(),
      static_cast<unsigned long long>(r.seed()));
  std::string out = buf;
  if (r.outcome() == v1::OUTCOME_EXACT_SOLUTION && st.lower_bound_s() > 0.0) {
    std::snprintf(buf, sizeof(buf), "\n  quality: cost %.3f x the lower bound %.1f s",
                  st.cost_s() / st.lower_bound_s(), st.lower_bound_s());
    out += buf;
  }
  if (const v1::RefineStatistics& refine = st.refinement(); refine.attempts() > 0) {
    std::snprintf(buf, sizeof(buf), "\n  refinement: %.1f s off in %llu of %llu attempts (%.0f ms)",
                  refine.saved_s(), static_cast<unsigned long long>(refine.accepted()),
                  static_cast<unsigned long long>(refine.attempts()), refine.time_s() * 1e3);
    out += buf;
  }
  if (!r.message().empty()) out += "\n  " + r.message();
  return out;
}

}  // namespace lcplan::client
