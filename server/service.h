// lcplan.v1.Planner on gRPC's callback API. ListMaps, ListModels and Predict answer inline in
// their reaction (they take microseconds); Plan and PlanStream are validated inline, then run on
// the WorkerPool, whose size is the admission limit: a plan that finds no free worker is refused
// with RESOURCE_EXHAUSTED at once. Every failure goes through ToGrpcStatus (status.h).
//
// Ownership: borrows the metrics and the pool, which must outlive the service and every call it
// started. Thread-safety: gRPC calls the handlers from its threads; SetCatalog, StartDrain and
// CancelAll may be called from any thread.
#ifndef LCPLAN_SERVER_SERVICE_H_
#define LCPLAN_SERVER_SERVICE_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "absl/functional/function_ref.h"
#include "lcplan/plan/plan.h"
#include "lcplan/v1/planner.grpc.pb.h"
#include "server/budget.h"
#include "server/catalog.h"
#include "server/convert.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/worker_pool.h"

namespace lcplan::server {

// A validated, admitted plan: everything a worker needs.
struct PlanJob {
  std::string request_id;
  plan::PlanWorld world;
  std::optional<plan::ValidQuery> query;  // set by Prepare; budget_ms is the effective budget
  EffectiveBudget budget;
  SamplePeriod samples;  // the request's sample_period_s, checked by Prepare
  std::chrono::steady_clock::time_point received;
};

class PlannerService final : public v1::Planner::CallbackService {
 public:
  PlannerService(const ServerOptions& options, ServiceMetrics* metrics, WorkerPool* pool);

  // Until a catalog is set every RPC but liveness answers UNAVAILABLE ("loading"). Swaps
  // atomically: each call uses the catalog current when it started (a plan keeps its artifacts,
  // shared, until it finishes), later calls see the new one.
  void SetCatalog(std::shared_ptr<const Catalog> catalog) { catalog_.store(std::move(catalog)); }
  // New plans are refused with UNAVAILABLE; running ones continue.
  void StartDrain() { draining_.store(true); }
  // Running planners stop at their next iteration (outcome CANCELLED).
  void CancelAll() { cancel_all_.store(true); }

  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* ctx, const v1::PlanRequest* request,
                                 v1::PlanResponse* response) override;
  grpc::ServerWriteReactor<v1::PlanProgress>* PlanStream(grpc::CallbackServerContext* ctx,
                                                         const v1::PlanRequest* request) override;
  grpc::ServerUnaryReactor* Predict(grpc::CallbackServerContext* ctx,
                                    const v1::PredictRequest* request,
                                    v1::PredictResponse* response) override;
  grpc::ServerUnaryReactor* ListMaps(grpc::CallbackServerContext* ctx,
                                     const v1::ListMapsRequest* request,
                                     v1::ListMapsResponse* response) override;
  grpc::ServerUnaryReactor* ListModels(grpc::CallbackServerContext* ctx,
                                       const v1::ListModelsRequest* request,
                                       v1::ListModelsResponse* response) override;

  // Used by the plan reactors (service.cc); public so they need no friendship.
  // Validates `request` and builds its job; on failure returns the status to finish with and
  // counts the rejection.
  grpc::Status Prepare(const grpc::CallbackServerContext& ctx, const v1::PlanRequest& request,
                       PlanJob* job);
  // Runs the planner for `job` on the calling (worker) thread, fills `response` and returns the
  // status to finish with. The planner stops early when the call is cancelled (client gone or
  // deadline passed) or CancelAll() was called. on_improvement may be empty.
  grpc::Status RunPlan(const PlanJob& job, const grpc::CallbackServerContext& ctx,
                       const plan::ImprovementFn& on_improvement, v1::PlanResponse* response);
  // Counts and logs a finished call; `detail` (the log line's request summary) is only called when
  // request logging is on.
  void Finished(Method method, const grpc::Status& status,
                std::chrono::steady_clock::time_point received,
                absl::FunctionRef<std::string()> detail);
  // Hands `task` to a free worker; RESOURCE_EXHAUSTED (counted) when every worker is busy.
  grpc::Status TrySubmit(WorkerPool::Task task);
  const ServerOptions& options() const { return options_; }
  // The bounds of PlanRequest.sample_period_s and of the samples an answer carries.
  SampleLimits sample_limits() const {
    return {options_.max_sample_period_s, options_.max_samples};
  }
  ServiceMetrics* metrics() { return metrics_; }

 private:
  grpc::Status Unavailable() const;
  grpc::Status DoPredict(const v1::PredictRequest& request, v1::PredictResponse* response);
  std::string NewRequestId();
  std::uint64_t NewSeed();

  const ServerOptions options_;
  ServiceMetrics* const metrics_;
  WorkerPool* const pool_;
  std::atomic<std::shared_ptr<const Catalog>> catalog_;
  std::atomic<bool> draining_{false};
  std::atomic<bool> cancel_all_{false};
  std::atomic<std::uint64_t> counter_{0};
  const std::uint64_t instance_;  // random per process: request ids and seeds differ per run
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_SERVICE_H_
