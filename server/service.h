// lcplan.v1.Planner on gRPC's callback API. ListMaps, ListModels and Predict answer inline in
// their reaction (they take microseconds); Plan and PlanStream are validated inline, then run on
// the WorkerPool, whose size is the admission limit: a plan that finds no free worker waits
// briefly for one (ServerOptions::admission_wait_ms) and is then refused with RESOURCE_EXHAUSTED.
// Every failure goes through ToGrpcStatus (status.h).
//
// Ownership: borrows the metrics and the pool, which must outlive the service and every call it
// started. Thread-safety: gRPC calls the handlers from its threads; SetCatalog, StartDrain and
// CancelAll may be called from any thread.
#ifndef LCPLAN_SERVER_SERVICE_H_
#define LCPLAN_SERVER_SERVICE_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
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
  std::optional<plan::ValidQuery> query;  // set by Prepare; budget_ms is the request's
  EffectiveBudget budget;  // set by Prepare, lowered by RefreshBudget as a worker starts the plan
  // When the plan stops: the call's cancellation (set by Prepare, polled while the call waits
  // for a worker too) and its deadline, the plan's end: `budget` from when RefreshBudget starts
  // it. What plan::Plan is handed.
  plan::Termination stop;
  SamplePeriod samples;  // the request's sample_period_s, checked by Prepare
  std::chrono::steady_clock::time_point received;
  std::string model;  // the request's model name (checked by Prepare): the metrics' label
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
  // Hands the plan `task` of `job` to a worker. When every worker is busy the task waits for one
  // for up to ServerOptions::admission_wait_ms, at most half of job's effective budget. Returns
  // OK when the task runs or waits, RESOURCE_EXHAUSTED (counted) when it is refused at once. A
  // task that waited and gets no worker is dropped: `refused_later` is then called, on the
  // pool's admission thread, with the status to finish the call with (RESOURCE_EXHAUSTED, or
  // CANCELLED when the client went away while it waited). A task that waited has its budget
  // lowered to what the client's deadline still leaves before it runs. `job` and `ctx` must
  // outlive the task and the callback.
  grpc::Status Submit(const grpc::CallbackServerContext& ctx, PlanJob* job, WorkerPool::Task task,
                      std::function<void(const grpc::Status&)> refused_later);
  const ServerOptions& options() const { return options_; }
  // The bounds of PlanRequest.sample_period_s and of the samples an answer carries.
  SampleLimits sample_limits() const {
    return {options_.max_sample_period_s, options_.max_samples};
  }
  ServiceMetrics* metrics() { return metrics_; }
  // The bounds of PlanRequest.obstacles / occupancy.
  scene::SceneLimits scene_limits() const {
    scene::SceneLimits limits;
    limits.max_obstacles = options_.max_obstacles;
    limits.max_occupancy_cells = options_.max_occupancy_cells;
    return limits;
  }

 private:
  grpc::Status Unavailable() const;
  grpc::Status CapacityExhausted() const;
  // The effective budget of a plan of request_ms whose call has the deadline of `ctx`, now.
  EffectiveBudget BudgetNow(const grpc::CallbackServerContext& ctx, double request_ms) const;
  // As a worker starts the plan (after an admission wait, or the hand-over to the worker): lowers
  // job's budget to what the deadline of `ctx` leaves now, and starts job->stop's deadline.
  void RefreshBudget(const grpc::CallbackServerContext& ctx, PlanJob* job) const;
  grpc::Status DoPredict(const v1::PredictRequest& request, v1::PredictResponse* response);
  // ListMaps and ListModels: `list` copies the catalog's entries into the response and returns how
  // many it copied; UNAVAILABLE (nothing listed) before the first catalog is published. `noun`
  // names the entries in the request log ("maps=3").
  grpc::ServerUnaryReactor* ListCatalog(grpc::CallbackServerContext* ctx, Method method,
                                        const char* noun,
                                        absl::FunctionRef<int(const Catalog&)> list);
  std::string NewRequestId();
  std::uint64_t NewSeed();

  const ServerOptions options_;
  ServiceMetrics* const metrics_;
  WorkerPool* const pool_;
  std::atomic<std::shared_ptr<const Catalog>> catalog_;
  std::atomic<bool> draining_{false};
  std::atomic<bool> cancel_all_{false};
  std::atomic<std::uint64_t> counter_{0};
  LatenessTracker lateness_;      // of plans that ran to their budget (RunPlan records them)
  const int predict_limit_;       // Predict calls answered at once
  std::atomic<int> predicts_{0};  // Predict calls in Predict() now, refused ones included
  const std::uint64_t instance_;  // random per process: request ids and seeds differ per run
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_SERVICE_H_
