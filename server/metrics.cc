#include "server/metrics.h"

#include <string>
#include <vector>

namespace lcplan::server {
namespace {

constexpr std::string_view kService = "lcplan.v1.Planner";

struct MethodInfo {
  std::string_view name;
  std::string_view type;  // go-grpc-prometheus grpc_type
};
constexpr std::array<MethodInfo, kNumMethods> kMethods = {{{"Plan", "unary"},
                                                           {"PlanStream", "server_stream"},
                                                           {"Predict", "unary"},
                                                           {"ListMaps", "unary"},
                                                           {"ListModels", "unary"}}};

constexpr std::array<std::string_view, kNumCodes> kGoNames = {
    "OK",       "Canceled",       "Unknown",          "InvalidArgument",   "DeadlineExceeded",
    "NotFound", "AlreadyExists",  "PermissionDenied", "ResourceExhausted", "FailedPrecondition",
    "Aborted",  "OutOfRange",     "Unimplemented",    "Internal",          "Unavailable",
    "DataLoss", "Unauthenticated"};
constexpr std::array<std::string_view, kNumCodes> kCanonicalNames = {
    "OK",        "CANCELLED",      "UNKNOWN",           "INVALID_ARGUMENT",   "DEADLINE_EXCEEDED",
    "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
    "ABORTED",   "OUT_OF_RANGE",   "UNIMPLEMENTED",     "INTERNAL",           "UNAVAILABLE",
    "DATA_LOSS", "UNAUTHENTICATED"};
constexpr std::array<std::string_view, 6> kRejectNames = {
    "capacity", "draining", "deadline", "invalid_argument", "not_found", "predict_capacity"};
constexpr std::array<std::string_view, 3> kWaitResults = {"admitted", "refused", "cancelled"};
constexpr std::array<std::string_view, 3> kArtifactKinds = {"model", "map", "directory"};
constexpr std::array<std::string_view, 6> kOutcomeNames = {"exact_solution", "approximate_solution",
                                                           "no_solution",    "start_invalid",
                                                           "goal_invalid",   "cancelled"};

int CodeIndex(grpc::StatusCode code) {
  const int i = static_cast<int>(code);
  return i >= 0 && i < kNumCodes ? i : static_cast<int>(grpc::StatusCode::UNKNOWN);
}

// Geometric bucket edges from `first` while <= `last`.
prometheus::Histogram::BucketBoundaries Geometric(double first, double factor, double last) {
  prometheus::Histogram::BucketBoundaries b;
  for (double v = first; v <= last * 1.0000001; v *= factor) b.push_back(v);
  return b;
}

prometheus::Labels MethodLabels(const MethodInfo& m) {
  return {{"grpc_type", std::string(m.type)},
          {"grpc_service", std::string(kService)},
          {"grpc_method", std::string(m.name)}};
}

}  // namespace

std::string_view MethodName(Method method) { return kMethods[static_cast<int>(method)].name; }

std::string_view GoCodeName(grpc::StatusCode code) { return kGoNames[CodeIndex(code)]; }
std::string_view CodeName(grpc::StatusCode code) { return kCanonicalNames[CodeIndex(code)]; }

ServiceMetrics::ServiceMetrics() : registry_(std::make_shared<prometheus::Registry>()) {
  using prometheus::BuildCounter;
  using prometheus::BuildGauge;
  using prometheus::BuildHistogram;
  auto& started = BuildCounter()
                      .Name("grpc_server_started_total")
                      .Help("Total number of RPCs started on the server.")
                      .Register(*registry_);
  auto& handled = BuildCounter()
                      .Name("grpc_server_handled_total")
                      .Help(
                          "Total number of RPCs completed on the server, regardless of success "
                          "or failure.")
                      .Register(*registry_);
  auto& handling = BuildHistogram()
                       .Name("grpc_server_handling_seconds")
                       .Help(
                           "Histogram of response latency (seconds) of gRPC that had been "
                           "application-level handled by the server.")
                       .Register(*registry_);
  // prom.DefBuckets, extended up to the largest budgets.
  const prometheus::Histogram::BucketBoundaries latency = {.005, .01, .025, .05, .1, .25, .5,
                                                           1,    2.5, 5,    10,  30, 60};
  for (int m = 0; m < kNumMethods; ++m) {
    const prometheus::Labels labels = MethodLabels(kMethods[m]);
    started_[m] = &started.Add(labels);
    handling_[m] = &handling.Add(labels, latency);
    for (int c = 0; c < kNumCodes; ++c) {
      prometheus::Labels with_code = labels;
      with_code["grpc_code"] = std::string(kGoNames[c]);
      handled_[m][c] = &handled.Add(with_code);
    }
  }
  auto& rejected = BuildCounter()
                       .Name("lcplan_rejected_total")
                       .Help(
                           "Calls refused before any work, by reason (predict_capacity: "
                           "Predict calls; the others: Plan and PlanStream).")
                       .Register(*registry_);
  for (size_t r = 0; r < kRejectNames.size(); ++r) {
    rejected_[r] = &rejected.Add({{"reason", std::string(kRejectNames[r])}});
  }
  outcomes_ = &BuildCounter()
                   .Name("lcplan_plan_outcomes_total")
                   .Help("Plans that ran, by outcome.")
                   .Register(*registry_);
  for (std::string_view o : kOutcomeNames) outcomes_->Add({{"outcome", std::string(o)}});
  iterations_ = &BuildHistogram()
                     .Name("lcplan_plan_iterations")
                     .Help("Planner iterations per plan.")
                     .Register(*registry_)
                     .Add({}, Geometric(10, 4, 1e7));
  first_solution_ = &BuildHistogram()
                         .Name("lcplan_first_solution_seconds")
                         .Help("Time to the first exact solution, seconds.")
                         .Register(*registry_)
                         .Add({}, Geometric(0.001, 2, 65.6));
  cost_ = &BuildHistogram()
               .Name("lcplan_solution_cost_seconds")
               .Help("Cost (trajectory duration) of exact solutions, seconds.")
               .Register(*registry_)
               .Add({}, Geometric(1, 2, 16384));
  obstacles_ = &BuildHistogram()
                    .Name("lcplan_plan_request_obstacles")
                    .Help("Obstacles in the request of each plan (PlanRequest.obstacles).")
                    .Register(*registry_)
                    .Add({}, prometheus::Histogram::BucketBoundaries{0, 1, 2, 4, 8, 16, 32, 64, 128,
                                                                     256, 512, 1024});
  with_patch_ = &BuildCounter()
                     .Name("lcplan_plans_with_occupancy_total")
                     .Help("Plans whose request carried an occupancy patch.")
                     .Register(*registry_)
                     .Add({});
  predict_ = &BuildHistogram()
                  .Name("lcplan_predict_seconds")
                  .Help("Time to answer one Predict request (whole batch), seconds.")
                  .Register(*registry_)
                  .Add({}, Geometric(1e-5, 2, 1.4));
  auto& waits = BuildCounter()
                    .Name("lcplan_admission_waits_total")
                    .Help(
                        "Plans that found every slot taken and waited for one, by how the wait "
                        "ended.")
                    .Register(*registry_);
  for (size_t r = 0; r < kWaitResults.size(); ++r) {
    waits_[r] = &waits.Add({{"result", std::string(kWaitResults[r])}});
  }
  wait_seconds_ = &BuildHistogram()
                       .Name("lcplan_admission_wait_seconds")
                       .Help("How long plans that found every slot taken waited, seconds.")
                       .Register(*registry_)
                       .Add({}, Geometric(0.0005, 2, 2.1));
  waiting_ = &BuildGauge()
                  .Name("lcplan_admission_waiting")
                  .Help("Plan and PlanStream calls waiting for a planner slot now.")
                  .Register(*registry_)
                  .Add({});
  inflight_ = &BuildGauge()
                   .Name("lcplan_inflight_plans")
                   .Help("Plan and PlanStream calls being planned now.")
                   .Register(*registry_)
                   .Add({});
  inflight_predicts_ = &BuildGauge()
                            .Name("lcplan_inflight_predicts")
                            .Help("Predict calls being answered now.")
                            .Register(*registry_)
                            .Add({});
  reloads_ = &BuildCounter()
                  .Name("lcplan_artifact_reloads_total")
                  .Help("Re-scans of the model and map directories (SIGHUP or interval).")
                  .Register(*registry_)
                  .Add({});
  auto& failures = BuildCounter()
                       .Name("lcplan_artifact_reload_failures_total")
                       .Help("Artifacts (or directories) a re-scan could not load, by kind.")
                       .Register(*registry_);
  for (size_t k = 0; k < kArtifactKinds.size(); ++k) {
    reload_failures_[k] = &failures.Add({{"kind", std::string(kArtifactKinds[k])}});
  }
  auto& loaded = BuildGauge()
                     .Name("lcplan_artifacts_loaded")
                     .Help("Models and maps being served, by kind.")
                     .Register(*registry_);
  for (size_t k = 0; k < loaded_.size(); ++k) {
    loaded_[k] = &loaded.Add({{"kind", std::string(kArtifactKinds[k])}});
  }
  RegisterModelHealth();
  lateness_ = &BuildGauge()
                   .Name("lcplan_deadline_lateness_seconds")
                   .Help(
                       "Lateness margin kept back from the last plan's budget (the largest "
                       "lateness of recent plans that ran to their budget), seconds.")
                   .Register(*registry_)
                   .Add({});
}

void ServiceMetrics::RegisterModelHealth() {
  using prometheus::BuildCounter;
  model_queries_ = &BuildCounter()
                        .Name("lcplan_model_queries_total")
                        .Help("Queries of a learned model: a planner's learned edges or Predict.")
                        .Register(*registry_);
  model_out_of_range_ = &BuildCounter()
                             .Name("lcplan_model_queries_out_of_range_total")
                             .Help(
                                 "Queries of a learned model with an input outside the range "
                                 "the model was trained on.")
                             .Register(*registry_);
  input_out_of_range_ = &BuildCounter()
                             .Name("lcplan_model_inputs_out_of_range_total")
                             .Help(
                                 "Out-of-range queries of a learned model by their first input "
                                 "outside the training range.")
                             .Register(*registry_);
  edges_measured_ = &BuildCounter()
                         .Name("lcplan_learned_edges_measured_total")
                         .Help("Learned planner edges propagated to measure their miss.")
                         .Register(*registry_);
  edges_within_ = &BuildCounter()
                       .Name("lcplan_learned_edges_within_epsilon_total")
                       .Help(
                           "Measured learned edges that ended within the paper's epsilon of "
                           "their waypoint.")
                       .Register(*registry_);
  edge_miss_ = &prometheus::BuildHistogram()
                    .Name("lcplan_learned_edge_miss_meters")
                    .Help("Position miss of measured learned edges from their waypoint, metres.")
                    .Register(*registry_);
}

void ServiceMetrics::RpcStarted(Method method) { started_[static_cast<int>(method)]->Increment(); }

void ServiceMetrics::RpcHandled(Method method, grpc::StatusCode code, double seconds) {
  const int m = static_cast<int>(method);
  handled_[m][CodeIndex(code)]->Increment();
  handling_[m]->Observe(seconds);
}

void ServiceMetrics::Rejected(RejectReason reason) {
  rejected_[static_cast<int>(reason)]->Increment();
}

void ServiceMetrics::PlanFinished(std::string_view outcome, double iterations,
                                  std::optional<double> first_solution_s,
                                  std::optional<double> cost_s) {
  outcomes_->Add({{"outcome", std::string(outcome)}}).Increment();
  iterations_->Observe(iterations);
  if (first_solution_s) first_solution_->Observe(*first_solution_s);
  if (cost_s) cost_->Observe(*cost_s);
}

void ServiceMetrics::SceneSeen(std::size_t obstacles, bool has_patch) {
  obstacles_->Observe(static_cast<double>(obstacles));
  if (has_patch) with_patch_->Increment();
}

void ServiceMetrics::PredictServed(double seconds) { predict_->Observe(seconds); }

void ServiceMetrics::AdmissionWaited(WaitResult result, double seconds) {
  waits_[static_cast<int>(result)]->Increment();
  wait_seconds_->Observe(seconds);
}

double ServiceMetrics::admission_wait_count(WaitResult result) const {
  return waits_[static_cast<int>(result)]->Value();
}

void ServiceMetrics::ArtifactsReloaded(double model_failures, double map_failures,
                                       double directory_failures) {
  reloads_->Increment();
  reload_failures_[0]->Increment(model_failures);
  reload_failures_[1]->Increment(map_failures);
  reload_failures_[2]->Increment(directory_failures);
}

void ServiceMetrics::ArtifactsLoaded(double models, double maps) {
  loaded_[0]->Set(models);
  loaded_[1]->Set(maps);
}

void ServiceMetrics::ModelQueried(const std::string& model, QuerySource source,
                                  std::span<const std::string_view> input_names,
                                  const plan::ModelHealthStats& health) {
  const prometheus::Labels by_source = {
      {"model", model}, {"source", source == QuerySource::kPlan ? "plan" : "predict"}};
  model_queries_->Add(by_source).Increment(static_cast<double>(health.queries));
  model_out_of_range_->Add(by_source).Increment(static_cast<double>(health.out_of_range));
  for (size_t i = 0; i < input_names.size() && i < health.out_of_range_by_input.size(); ++i) {
    if (health.out_of_range_by_input[i] == 0) continue;
    input_out_of_range_->Add({{"model", model}, {"input", std::string(input_names[i])}})
        .Increment(static_cast<double>(health.out_of_range_by_input[i]));
  }
  if (health.measured == 0) return;
  const prometheus::Labels by_model = {{"model", model}};
  edges_measured_->Add(by_model).Increment(static_cast<double>(health.measured));
  edges_within_->Add(by_model).Increment(static_cast<double>(health.within_epsilon));
  const prometheus::Histogram::BucketBoundaries bounds(plan::kModelHealthMissBucketsM.begin(),
                                                       plan::kModelHealthMissBucketsM.end());
  std::vector<double> counts(health.miss_counts.begin(), health.miss_counts.end());
  edge_miss_->Add(by_model, bounds).ObserveMultiple(counts, health.miss_sum_m);
}

double ServiceMetrics::reload_count() const { return reloads_->Value(); }

double ServiceMetrics::reload_failure_count(std::string_view kind) const {
  for (size_t k = 0; k < kArtifactKinds.size(); ++k) {
    if (kArtifactKinds[k] == kind) return reload_failures_[k]->Value();
  }
  return 0.0;
}

double ServiceMetrics::handled_count(Method method, grpc::StatusCode code) const {
  return handled_[static_cast<int>(method)][CodeIndex(code)]->Value();
}

double ServiceMetrics::rejected_count(RejectReason reason) const {
  return rejected_[static_cast<int>(reason)]->Value();
}

}  // namespace lcplan::server
