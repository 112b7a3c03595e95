// The server's Prometheus metrics (prometheus-cpp 1.0.1), named as go-grpc-prometheus names the
// standard gRPC server families, plus lcplan's planning families. Every label has a small fixed
// set of values, and every (method, code) series exists from start-up at zero.
//
// Thread-safety: all methods may be called concurrently (prometheus-cpp metrics are atomic).
#ifndef LCPLAN_SERVER_METRICS_H_
#define LCPLAN_SERVER_METRICS_H_

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "grpcpp/support/status.h"
#include "lcplan/plan/plan.h"
#include "prometheus/counter.h"
#include "prometheus/family.h"
#include "prometheus/gauge.h"
#include "prometheus/histogram.h"
#include "prometheus/registry.h"

namespace lcplan::server {

// The RPCs of lcplan.v1.Planner.
enum class Method { kPlan, kPlanStream, kPredict, kListMaps, kListModels };
inline constexpr int kNumMethods = 5;
// "Plan", "PlanStream", ... (the gRPC method name).
std::string_view MethodName(Method method);
inline constexpr int kNumCodes = 17;  // grpc::StatusCode 0..16

// grpc-go's name of a status code ("OK", "Canceled", "InvalidArgument", ...), used as the
// grpc_code label value.
std::string_view GoCodeName(grpc::StatusCode code);
// The canonical name ("OK", "CANCELLED", "INVALID_ARGUMENT", ...), used in logs and by clients.
std::string_view CodeName(grpc::StatusCode code);

// Why an RPC was refused before any planning (label of lcplan_rejected_total). kPredictCapacity:
// a Predict past --max-inflight-predicts (the others are Plan / PlanStream reasons).
enum class RejectReason {
  kCapacity,
  kDraining,
  kDeadline,
  kInvalidArgument,
  kNotFound,
  kPredictCapacity
};
// How a plan's wait for a free slot ended (label of lcplan_admission_waits_total).
enum class WaitResult { kAdmitted, kRefused, kCancelled };
// Who asked a model (label `source` of lcplan_model_queries_total and
// lcplan_model_queries_out_of_range_total): a planner's learned edges or a Predict call.
enum class QuerySource { kPlan, kPredict };

class ServiceMetrics {
 public:
  ServiceMetrics();
  ServiceMetrics(const ServiceMetrics&) = delete;
  ServiceMetrics& operator=(const ServiceMetrics&) = delete;

  // For Exposer::RegisterCollectable and for tests (TextSerializer).
  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }

  void RpcStarted(Method method);
  void RpcHandled(Method method, grpc::StatusCode code, double seconds);
  void Rejected(RejectReason reason);
  // `outcome` is the Outcome enum's short name ("exact_solution", ...).
  void PlanFinished(std::string_view outcome, double iterations,
                    std::optional<double> first_solution_s, std::optional<double> cost_s);
  // A plan's request world: its obstacles (lcplan_plan_request_obstacles) and whether it had an
  // occupancy patch (lcplan_plans_with_occupancy_total).
  void SceneSeen(std::size_t obstacles, bool has_patch);
  void PredictServed(double seconds);
  // A plan that found every slot taken and waited `seconds` for one
  // (lcplan_admission_waits_total{result} and lcplan_admission_wait_seconds).
  void AdmissionWaited(WaitResult result, double seconds);
  // One artifact rescan (lcplan_artifact_reloads_total) and its failures by kind
  // (lcplan_artifact_reload_failures_total{kind="model"|"map"|"directory"}).
  void ArtifactsReloaded(double model_failures, double map_failures, double directory_failures);
  // The artifacts being served now (lcplan_artifacts_loaded{kind="model"|"map"}).
  void ArtifactsLoaded(double models, double maps);
  // What model `model` (its name, as loaded) was asked and how its answers fared
  // (plan::ModelHealthStats; a Predict call fills only queries and out_of_range*): adds
  // lcplan_model_queries_total{model,source}, lcplan_model_queries_out_of_range_total{model,
  // source}, lcplan_model_inputs_out_of_range_total{model,input} (input_names: the model's, in
  // its input order) and, when edges were measured, lcplan_learned_edges_measured_total{model},
  // lcplan_learned_edges_within_epsilon_total{model} and lcplan_learned_edge_miss_meters{model}.
  void ModelQueried(const std::string& model, QuerySource source,
                    std::span<const std::string_view> input_names,
                    const plan::ModelHealthStats& health);
  // The lateness margin the last plan's budget kept back (LatenessTracker::MarginMs, capped by
  // --deadline-lateness-max-ms), seconds (lcplan_deadline_lateness_seconds).
  void DeadlineLatenessKept(double seconds) { lateness_->Set(seconds); }
  prometheus::Gauge& inflight_plans() { return *inflight_; }
  // Predict calls being answered now (lcplan_inflight_predicts).
  prometheus::Gauge& inflight_predicts() { return *inflight_predicts_; }
  // Plans waiting for a slot now (lcplan_admission_waiting).
  prometheus::Gauge& waiting_plans() { return *waiting_; }

  double handled_count(Method method, grpc::StatusCode code) const;
  double rejected_count(RejectReason reason) const;
  double admission_wait_count(WaitResult result) const;
  double reload_count() const;
  // kind: "model", "map" or "directory"; 0 for anything else.
  double reload_failure_count(std::string_view kind) const;

 private:
  // The lcplan_model_* and lcplan_learned_edge* families (their series appear per model).
  void RegisterModelHealth();

  std::shared_ptr<prometheus::Registry> registry_;
  std::array<prometheus::Counter*, kNumMethods> started_{};
  std::array<std::array<prometheus::Counter*, kNumCodes>, kNumMethods> handled_{};
  std::array<prometheus::Histogram*, kNumMethods> handling_{};
  std::array<prometheus::Counter*, 6> rejected_{};
  prometheus::Family<prometheus::Counter>* outcomes_ = nullptr;
  prometheus::Histogram* iterations_ = nullptr;
  prometheus::Histogram* first_solution_ = nullptr;
  prometheus::Histogram* cost_ = nullptr;
  prometheus::Histogram* predict_ = nullptr;
  prometheus::Histogram* obstacles_ = nullptr;
  prometheus::Counter* with_patch_ = nullptr;
  std::array<prometheus::Counter*, 3> waits_{};  // admitted, refused, cancelled
  prometheus::Histogram* wait_seconds_ = nullptr;
  prometheus::Gauge* inflight_ = nullptr;
  prometheus::Gauge* inflight_predicts_ = nullptr;
  prometheus::Gauge* waiting_ = nullptr;
  prometheus::Counter* reloads_ = nullptr;
  std::array<prometheus::Counter*, 3> reload_failures_{};  // model, map, directory
  std::array<prometheus::Gauge*, 2> loaded_{};             // model, map
  // Per model (labels added as models are asked).
  prometheus::Family<prometheus::Counter>* model_queries_ = nullptr;
  prometheus::Family<prometheus::Counter>* model_out_of_range_ = nullptr;
  prometheus::Family<prometheus::Counter>* input_out_of_range_ = nullptr;
  prometheus::Family<prometheus::Counter>* edges_measured_ = nullptr;
  prometheus::Family<prometheus::Counter>* edges_within_ = nullptr;
  prometheus::Family<prometheus::Histogram>* edge_miss_ = nullptr;
  prometheus::Gauge* lateness_ = nullptr;
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_METRICS_H_
