#include "client/json.h"

#include "client/requests.h"
#include "google/protobuf/util/json_util.h"

namespace lcplan::client {
namespace {

template <typename Repeated>
Json Numbers(const Repeated& values) {
  Json out = Json::array();
  for (double v : values) out.push_back(v);
  return out;
}

}  // namespace

std::string ProtoJsonLine(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = false;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string out;
  if (!google::protobuf::util::MessageToJsonString(message, &out, options).ok()) {
    // Only invalid UTF-8 fails the printer (the server's strings are UTF-8 already).
    return JsonLine(Json{{"error", "message is not printable as JSON"}});
  }
  return out;
}

Json TrajectoryJson(const v1::Trajectory& trajectory) {
  Json states = Json::array();
  for (const v1::State& s : trajectory.states()) states.push_back(Numbers(s.values()));
  Json controls = Json::array();
  for (const v1::Control& c : trajectory.controls()) controls.push_back(Numbers(c.values()));
  Json out;
  out["states"] = std::move(states);
  out["controls"] = std::move(controls);
  out["durations_s"] = Numbers(trajectory.durations_s());
  out["step_s"] = trajectory.step_s();
  if (trajectory.samples_size() > 0) {
    Json samples = Json::array();
    for (const v1::TimedState& t : trajectory.samples()) {
      Json row = Numbers(t.state().values());
      row.insert(row.begin(), t.time_s());
      samples.push_back(std::move(row));
    }
    out["samples"] = std::move(samples);
  }
  return out;
}

Json PlanResponseJson(const v1::PlanResponse& r) {
  const v1::PlanStatistics& st = r.statistics();
  Json out;
  out["request_id"] = r.request_id();
  out["outcome"] = OutcomeShortName(r.outcome());
  out["message"] = r.message();
  out["seed"] = r.seed();
  out["cost_s"] = st.cost_s();
  out["iterations"] = st.iterations();
  out["tree_size"] = st.tree_size();
  out["first_solution_s"] = st.has_first_solution_s() ? Json(st.first_solution_s()) : Json();
  out["first_solution_iteration"] =
      st.has_first_solution_iteration() ? Json(st.first_solution_iteration()) : Json();
  out["elapsed_s"] = st.elapsed_s();
  out["effective_budget_ms"] = st.effective_budget_ms();
  out["goal_distance_m"] = st.goal_distance_m();
  out["straight_line_bound_s"] = st.straight_line_bound_s();
  out["lower_bound_s"] = st.lower_bound_s();
  const v1::RefineStatistics& refine = st.refinement();
  out["refinement"] = Json{{"attempts", refine.attempts()},
                           {"accepted", refine.accepted()},
                           {"saved_s", refine.saved_s()},
                           {"time_s", refine.time_s()}};
  Json trace = Json::array();
  for (const v1::CostSample& c : st.cost_trace()) {
    trace.push_back(Json::array({c.time_s(), c.iteration(), c.cost_s()}));
  }
  out["cost_trace"] = std::move(trace);
  out["trajectory"] = TrajectoryJson(r.trajectory());
  return out;
}

std::string PlanJson(const v1::PlanResponse& response, double latency_ms) {
  Json out = PlanResponseJson(response);
  out["latency_ms"] = latency_ms;
  return JsonLine(out);
}

std::string ImprovementJson(const v1::Improvement& imp, double received_ms) {
  Json out;
  out["type"] = "improvement";
  out["time_s"] = imp.sample().time_s();
  out["iteration"] = imp.sample().iteration();
  out["cost_s"] = imp.sample().cost_s();
  out["received_ms"] = received_ms;
  out["trajectory"] = TrajectoryJson(imp.trajectory());
  return JsonLine(out);
}

std::string FinalJson(const v1::PlanResponse& response, double latency_ms) {
  Json out;
  out["type"] = "final";
  out.update(PlanResponseJson(response));
  out["latency_ms"] = latency_ms;
  return JsonLine(out);
}

std::string CheckJson(const check::CheckResult& r) {
  Json out;
  out["type"] = "check";
  out["verdict"] = check::VerdictName(r.verdict);
  out["detail"] = r.detail;
  out["violation_time_s"] = r.violation_time_s >= 0 ? Json(r.violation_time_s) : Json(nullptr);
  out["obstacle_index"] = r.obstacle_index >= 0 ? Json(r.obstacle_index) : Json(nullptr);
  out["obstacle_id"] = r.obstacle_id;
  out["min_clearance_m"] = r.min_clearance_m;
  out["min_obstacle_clearance_m"] = r.min_obstacle_clearance_m;
  out["max_state_error"] = r.max_state_error;
  out["samples"] = r.samples;
  return JsonLine(out);
}

std::string HealthJson(const std::string& service, const std::string& status) {
  Json out;
  out["service"] = service;
  out["status"] = status;
  return JsonLine(out);
}

std::string MapsJson(const v1::ListMapsResponse& response) {
  Json maps = Json::array();
  for (const v1::MapInfo& m : response.maps()) {
    Json map;
    map["name"] = m.name();
    map["width_cells"] = m.width_cells();
    map["height_cells"] = m.height_cells();
    map["resolution_m"] = m.resolution_m();
    map["width_m"] = m.width_m();
    map["height_m"] = m.height_m();
    map["radius_m"] = m.radius_m();
    map["free_cells"] = m.free_cells();
    map["medial_axis_nodes"] = m.medial_axis_nodes();
    map["medial_axis_edges"] = m.medial_axis_edges();
    map["origin_x_m"] = m.origin_x_m();
    map["origin_y_m"] = m.origin_y_m();
    maps.push_back(std::move(map));
  }
  Json out;
  out["maps"] = std::move(maps);
  return JsonLine(out);
}

std::string ModelsJson(const v1::ListModelsResponse& response) { return ProtoJsonLine(response); }

std::string PredictJson(const v1::PredictResponse& response) {
  Json predictions = Json::array();
  for (const v1::Prediction& p : response.predictions()) {
    Json one;
    one["control"] = Numbers(p.control().values());
    one["duration_s"] = p.duration_s();
    one["reached"] = Numbers(p.reached().values());
    one["position_error_m"] = p.position_error_m();
    one["heading_error_rad"] = p.heading_error_rad();
    predictions.push_back(std::move(one));
  }
  Json out;
  out["predictions"] = std::move(predictions);
  return JsonLine(out);
}

}  // namespace lcplan::client
