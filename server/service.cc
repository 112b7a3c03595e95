#include "server/service.h"

#include <algorithm>
#include <random>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "absl/time/time.h"
#include "lcplan/learn/features.h"
#include "lcplan/sync/mutex.h"
#include "server/convert.h"
#include "server/names.h"
#include "server/plan_limits.h"
#include "server/status.h"
#include "spdlog/spdlog.h"

namespace lcplan::server {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::string_view LimitName(BudgetLimit limit) {
  switch (limit) {
    case BudgetLimit::kRequest:
      return "request";
    case BudgetLimit::kServerMax:
      return "server_max";
    case BudgetLimit::kDeadline:
      return "deadline";
  }
  return "?";
}

// A request's name field as logged: the first RequestLimits::max_name_bytes bytes (a request
// refused for a longer name is still logged, clipped).
std::string_view Clipped(std::string_view name) {
  return name.substr(0, RequestLimits{}.max_name_bytes);
}

// The outcome as people read it, the spelling of the client's output and of the outcome metric's
// label ("exact_solution"); the wire keeps the enum's name.
std::string OutcomeLogName(v1::Outcome outcome) {
  absl::string_view name = v1::Outcome_Name(outcome);
  absl::ConsumePrefix(&name, "OUTCOME_");
  return absl::AsciiStrToLower(name);
}

// The per-request log fields of a plan call.
std::string DescribePlan(const v1::PlanRequest& request, const PlanJob& job,
                         const v1::PlanResponse* response) {
  std::string out =
      absl::StrFormat("id=%s map=%s model=%s planner=%s budget_ms=%g",
                      job.request_id.empty() ? "-" : job.request_id, Clipped(request.map()),
                      Clipped(request.model()), Clipped(request.planner()), request.budget_ms());
  if (job.budget.budget_ms > 0) {
    absl::StrAppendFormat(&out, " effective_ms=%.1f limit=%s", job.budget.budget_ms,
                          LimitName(job.budget.limit));
  }
  if (response != nullptr && response->outcome() != v1::OUTCOME_UNSPECIFIED) {
    const v1::PlanStatistics& st = response->statistics();
    absl::StrAppendFormat(&out, " outcome=%s cost_s=%.2f iterations=%d tree=%d seed=%d",
                          OutcomeLogName(response->outcome()), st.cost_s(), st.iterations(),
                          st.tree_size(), response->seed());
  }
  return out;
}

// Finishes a stream: improvements are coalesced (one write in flight; a newer improvement replaces
// a pending one), the final response is written last. gRPC may run OnWriteDone on its threads
// while the worker offers improvements, hence mu_; gRPC calls are made outside the lock so that
// OnDone (delete this) can never run while this object still holds it.
class PlanStreamReactor final : public grpc::ServerWriteReactor<v1::PlanProgress> {
 public:
  PlanStreamReactor(PlannerService* service, grpc::CallbackServerContext* ctx,
                    const v1::PlanRequest* request)
      : service_(service), ctx_(ctx), request_(request) {
    job_.received = Clock::now();
    service_->metrics()->RpcStarted(Method::kPlanStream);
    grpc::Status status = service_->Prepare(*ctx_, *request_, &job_);
    if (status.ok()) {
      status = service_->Submit(
          *ctx_, &job_, [this](WorkerPool::Slot& slot) { Work(slot); },
          [this](const grpc::Status& refused) { Refuse(refused); });
    }
    if (!status.ok()) Refuse(status);
  }

  void OnWriteDone(bool ok) override {
    mu_.Lock();
    writing_ = false;
    if (!ok) write_failed_ = true;
    UnlockAndNext();
  }
  void OnDone() override { delete this; }

 private:
  // Ends a call that does not plan; nothing else has started on it.
  void Refuse(const grpc::Status& status) {
    service_->Finished(Method::kPlanStream, status, job_.received,
                       [&] { return DescribePlan(*request_, job_, nullptr); });
    Finish(status);
  }

  // On a worker. The slot is freed before the final write, so a client that sends its next call
  // as soon as it has the answer is admitted.
  void Work(WorkerPool::Slot& slot) {
    v1::PlanResponse response;
    grpc::Status status = service_->RunPlan(
        job_, *ctx_,
        [this](const plan::CostSample& sample, const plan::Trajectory& trajectory) {
          Offer(sample, trajectory);
        },
        &response);
    service_->Finished(Method::kPlanStream, status, job_.received,
                       [&] { return DescribePlan(*request_, job_, &response); });
    slot.Release();
    mu_.Lock();
    status_ = status;
    if (status.ok()) *final_.mutable_final() = std::move(response);
    done_ = true;
    UnlockAndNext();  // must be the last use of `this`
  }

  // `trajectory` is valid: plan::Plan checks every improvement before it reports it. An
  // improvement with more samples than an answer may carry is not streamed (planner.proto).
  void Offer(const plan::CostSample& sample, const plan::Trajectory& trajectory) {
    v1::PlanProgress progress;
    SampleToProto(sample, progress.mutable_improvement()->mutable_sample());
    v1::Trajectory* out = progress.mutable_improvement()->mutable_trajectory();
    TrajectoryToProto(trajectory, job_.world.robot, out);
    const SampleLimits limits = service_->sample_limits();
    if (!SamplesToProto(trajectory, job_.world.robot, job_.samples, limits, out).ok()) return;
    mu_.Lock();
    pending_ = std::move(progress);
    has_pending_ = true;
    UnlockAndNext();
  }

  // Decides the next gRPC operation under the lock, releases it, then starts the operation.
  void UnlockAndNext() RELEASE(mu_) {
    enum { kNothing, kWrite, kWriteFinal, kFinish } op = kNothing;
    if (writing_ || finished_) {
      op = kNothing;
    } else if (write_failed_) {
      if (done_) op = kFinish;
    } else if (has_pending_) {
      current_ = std::move(pending_);
      has_pending_ = false;
      op = kWrite;
    } else if (done_) {
      op = status_.ok() ? kWriteFinal : kFinish;
    }
    if (op == kWrite) writing_ = true;
    if (op == kWriteFinal || op == kFinish) finished_ = true;
    const grpc::Status status =
        write_failed_ && status_.ok()
            ? grpc::Status(grpc::StatusCode::CANCELLED, "stream write failed")
            : status_;
    mu_.Unlock();
    switch (op) {
      case kWrite:
        StartWrite(&current_);
        break;
      case kWriteFinal:
        StartWriteAndFinish(&final_, grpc::WriteOptions(), grpc::Status::OK);
        break;
      case kFinish:
        Finish(status);
        break;
      case kNothing:
        break;
    }
  }

  PlannerService* const service_;
  grpc::CallbackServerContext* const ctx_;
  const v1::PlanRequest* const request_;
  PlanJob job_;  // written in the constructor (and its budget before Work), read-only afterwards

  // Locked and unlocked by hand (mu_.Lock() ... UnlockAndNext()) because the unlock must come
  // before the gRPC call that may delete this.
  sync::Mutex mu_;
  // The message being written: set under mu_ when a write starts, read by gRPC until it is done.
  v1::PlanProgress current_;
  v1::PlanProgress pending_ GUARDED_BY(mu_);
  // Written under mu_ before the final write starts, read by gRPC after.
  v1::PlanProgress final_;
  grpc::Status status_ GUARDED_BY(mu_);
  bool has_pending_ GUARDED_BY(mu_) = false;
  bool writing_ GUARDED_BY(mu_) = false;
  bool write_failed_ GUARDED_BY(mu_) = false;
  bool done_ GUARDED_BY(mu_) = false;      // the worker has finished
  bool finished_ GUARDED_BY(mu_) = false;  // Finish was started
};

// The training-range check of a Predict batch (Prediction::out_of_range_input): queries,
// out_of_range and out_of_range_by_input of a ModelHealthStats, nothing measured.
plan::ModelHealthStats RangeCheck(std::span<const learn::Prediction> predictions) {
  plan::ModelHealthStats health;
  for (const learn::Prediction& p : predictions) health.AddQuery(p.out_of_range_input);
  return health;
}

}  // namespace

PlannerService::PlannerService(const ServerOptions& options, ServiceMetrics* metrics,
                               WorkerPool* pool)
    : options_(options),
      metrics_(metrics),
      pool_(pool),
      predict_limit_(options.max_inflight_predicts > 0
                         ? options.max_inflight_predicts
                         : std::max(1, static_cast<int>(std::thread::hardware_concurrency()) -
                                           pool->capacity())),
      instance_(std::random_device{}()) {}

grpc::Status PlannerService::Unavailable() const {
  return ToGrpcStatus(absl::UnavailableError(
      draining_.load() ? "the server is draining (shutting down); retry on another replica"
                       : "the server is still loading its models and maps; retry with backoff"));
}

std::string PlannerService::NewRequestId() {
  return absl::StrFormat("%08x-%d", static_cast<std::uint32_t>(instance_), ++counter_);
}

std::uint64_t PlannerService::NewSeed() { return SplitMix64(instance_ ^ (++counter_ << 20)); }

grpc::Status PlannerService::CapacityExhausted() const {
  return ToGrpcStatus(absl::ResourceExhaustedError(absl::StrFormat(
      "all %d planner workers are busy (--max-inflight); retry with backoff", pool_->capacity())));
}

EffectiveBudget PlannerService::BudgetNow(const grpc::CallbackServerContext& ctx,
                                          double request_ms) const {
  const double lateness_ms =
      std::min(options_.deadline_lateness_max_ms, lateness_.MarginMs(Clock::now()));
  metrics_->DeadlineLatenessKept(lateness_ms / 1e3);
  return ComputeBudget(request_ms, options_.max_budget_ms, options_.deadline_margin_ms,
                       ctx.deadline(), std::chrono::system_clock::now(),
                       options_.deadline_margin_fraction, lateness_ms);
}

void PlannerService::RefreshBudget(const grpc::CallbackServerContext& ctx, PlanJob* job) const {
  const EffectiveBudget now = BudgetNow(ctx, job->budget.budget_ms);
  // A wait is at most half the budget, so some is left; the guard keeps the budget positive
  // should the clock jump.
  if (now.budget_ms < job->budget.budget_ms && now.budget_ms > 0.0) {
    job->budget = {now.budget_ms, BudgetLimit::kDeadline};
  }
  // The planner starts now: its deadline, and its lateness, are measured from here, so that an
  // admission wait of a call the deadline does not limit is not taken for a late answer.
  job->stop.StartMs(job->budget.budget_ms);
}

grpc::Status PlannerService::Submit(const grpc::CallbackServerContext& ctx, PlanJob* job,
                                    WorkerPool::Task task,
                                    std::function<void(const grpc::Status&)> refused_later) {
  WorkerPool::Admission admission;
  admission.max_wait = absl::Milliseconds(
      std::min(options_.admission_wait_ms, 0.5 * std::max(job->budget.budget_ms, 0.0)));
  admission.cancelled = [job] { return job->stop.Cancelled(); };
  const Clock::time_point queued = Clock::now();
  // The waiting gauge counts the call once Submit says it waits; whichever of Submit's return and
  // the wait's end comes second adjusts it, so a call that did not wait is never counted and one
  // that waited never stays counted.
  auto waiting = std::make_shared<std::atomic<int>>(0);
  const auto wait_ended = [this, waiting] {
    if (waiting->fetch_add(1) == 1) metrics_->waiting_plans().Decrement();
  };
  admission.refused = [this, queued, wait_ended,
                       refused_later = std::move(refused_later)](WorkerPool::Refusal why) {
    wait_ended();
    const bool cancelled = why == WorkerPool::Refusal::kCancelled;
    metrics_->AdmissionWaited(cancelled ? WaitResult::kCancelled : WaitResult::kRefused,
                              SecondsSince(queued));
    if (cancelled) {
      refused_later(ToGrpcStatus(
          absl::CancelledError("the call was cancelled while it waited for a planner worker")));
      return;
    }
    metrics_->Rejected(RejectReason::kCapacity);
    refused_later(CapacityExhausted());
  };
  WorkerPool::Task run = [this, &ctx, job, wait_ended,
                          task = std::move(task)](WorkerPool::Slot& slot) {
    if (slot.waited().has_value()) {
      wait_ended();
      metrics_->AdmissionWaited(WaitResult::kAdmitted, absl::ToDoubleSeconds(*slot.waited()));
    }
    // The budget was set when the call arrived; the time until this worker runs (an admission
    // wait, or milliseconds of scheduling on a busy machine) comes off it.
    RefreshBudget(ctx, job);
    task(slot);
  };
  const WorkerPool::Submitted submitted = pool_->Submit(std::move(run), std::move(admission));
  if (submitted == WorkerPool::Submitted::kWaiting && waiting->fetch_add(1) == 0) {
    metrics_->waiting_plans().Increment();  // the wait has not ended yet
  }
  if (submitted != WorkerPool::Submitted::kRefused) return grpc::Status::OK;
  metrics_->Rejected(RejectReason::kCapacity);
  return CapacityExhausted();
}

grpc::Status PlannerService::Prepare(const grpc::CallbackServerContext& ctx,
                                     const v1::PlanRequest& request, PlanJob* job) {
  // Bounds first: nothing reads (or logs) a field before its size is checked.
  absl::Status bounds = CheckPlanRequestBounds(request);
  if (bounds.ok()) bounds = CheckPlanRequestNames(request);
  if (!bounds.ok()) {
    metrics_->Rejected(RejectReason::kInvalidArgument);
    return ToGrpcStatus(bounds);
  }
  job->request_id = request.request_id().empty() ? NewRequestId() : request.request_id();
  const std::shared_ptr<const Catalog> catalog = catalog_.load();
  if (catalog == nullptr || draining_.load()) {
    metrics_->Rejected(RejectReason::kDraining);
    return Unavailable();
  }
  const MapEntry* map = catalog->FindMap(request.map());
  const ModelEntry* model = catalog->FindModel(request.model());
  if (map == nullptr || model == nullptr) {
    metrics_->Rejected(RejectReason::kNotFound);
    return ToGrpcStatus(absl::NotFoundError(
        map == nullptr
            ? absl::StrFormat("map \"%s\" is not loaded (ListMaps names the loaded maps)",
                              request.map())
            : absl::StrFormat("model \"%s\" is not loaded (ListModels names the loaded models)",
                              request.model())));
  }
  job->model = request.model();
  job->world.bundle = map->bundle;
  job->world.controller = model->controller;
  job->world.robot = model->controller->robot();
  absl::StatusOr<plan::PlanQuery> query = QueryFromRequest(request, job->world.robot, NewSeed());
  if (query.ok()) {
    query->max_tree_nodes =
        MaxTreeNodes(options_.max_plan_memory_mb, query->planner, query->blossom);
  }
  absl::StatusOr<scene::SceneSpec> scene =
      query.ok() ? SceneSpecFromRequest(request) : query.status();
  absl::Status world =
      scene.ok() ? plan::SetScene(&job->world, *scene, scene_limits()) : scene.status();
  if (world.ok()) world = WarmStartFromRequest(request, job->world, &*query);
  absl::StatusOr<plan::ValidQuery> valid =
      world.ok() ? plan::ValidQuery::Create(job->world, *std::move(query)) : world;
  absl::StatusOr<SamplePeriod> samples =
      valid.ok() ? SamplePeriodFromRequest(request, job->world.robot, sample_limits())
                 : valid.status();
  if (samples.ok()) {
    // Refused before planning when no answer could carry its samples (plan_limits.h).
    const absl::Status fits =
        CheckSamplesCanFit(valid->query(), job->world.robot, *samples, sample_limits());
    if (!fits.ok()) samples = fits;
  }
  if (!samples.ok()) {
    metrics_->Rejected(RejectReason::kInvalidArgument);
    return ToGrpcStatus(samples.status());
  }
  job->query = *std::move(valid);
  job->samples = *samples;
  job->budget = BudgetNow(ctx, request.budget_ms());  // > 0: checked by ValidQuery::Create
  if (job->budget.budget_ms <= 0.0) {
    metrics_->Rejected(RejectReason::kDeadline);
    return ToGrpcStatus(absl::DeadlineExceededError(absl::StrFormat(
        "the client deadline leaves no time to plan (%.1f ms after the %.1f ms margin)",
        job->budget.budget_ms, options_.deadline_margin_ms)));
  }
  job->stop = plan::Termination(
      [this, &ctx] { return cancel_all_.load(std::memory_order_relaxed) || ctx.IsCancelled(); });
  return grpc::Status::OK;
}

grpc::Status PlannerService::RunPlan(const PlanJob& job, const grpc::CallbackServerContext& ctx,
                                     const plan::ImprovementFn& on_improvement,
                                     v1::PlanResponse* response) {
  metrics_->inflight_plans().Increment();
  // plan::Plan checks the trajectory it returns (plan.h), so it is not checked again here.
  const plan::PlanResult result = plan::Plan(job.world, *job.query, job.stop, on_improvement);
  absl::Status status = absl::OkStatus();
  if (status.ok() && ctx.IsCancelled()) {
    const bool expired = ctx.deadline() <= std::chrono::system_clock::now();
    status = expired ? absl::DeadlineExceededError("the client deadline passed while planning")
                     : absl::CancelledError("the client cancelled the call");
  }
  response->set_request_id(job.request_id);
  response->set_seed(job.query->query().seed);
  ResultToResponse(result, job.world.robot, job.budget.budget_ms, response);
  if (status.ok() && job.samples.on() && !result.trajectory.empty()) {
    status = SamplesToProto(result.trajectory, job.world.robot, job.samples, sample_limits(),
                            response->mutable_trajectory());
  }
  metrics_->SceneSeen(job.world.scene == nullptr ? 0 : job.world.scene->obstacle_count(),
                      job.world.scene != nullptr && job.world.scene->has_patch());
  metrics_->PlanFinished(
      plan::OutcomeName(result.outcome), static_cast<double>(result.stats.iterations),
      result.stats.first_solution_s,
      result.outcome == plan::Outcome::kExactSolution ? std::optional<double>(result.stats.cost_s)
                                                      : std::nullopt);
  if (result.stats.model_health.queries > 0) {
    metrics_->ModelQueried(job.model, QuerySource::kPlan,
                           learn::FeatureNames(job.world.robot.system()),
                           result.stats.model_health);
  }
  metrics_->inflight_plans().Decrement();
  // Only a plan that ran until its budget ended says how late answers come; one that stopped
  // early (an iteration cap, its first solution, a cancel) answers before its planned end.
  if (result.stats.elapsed_s * 1e3 >= job.budget.budget_ms) {
    const Clock::time_point now = Clock::now();
    lateness_.Record(std::chrono::duration<double, std::milli>(now - job.stop.deadline()).count(),
                     now);
    metrics_->DeadlineLatenessKept(
        std::min(options_.deadline_lateness_max_ms, lateness_.MarginMs(now)) / 1e3);
  }
  return ToGrpcStatus(status);
}

void PlannerService::Finished(Method method, const grpc::Status& status, Clock::time_point received,
                              absl::FunctionRef<std::string()> detail) {
  const double seconds = SecondsSince(received);
  metrics_->RpcHandled(method, status.error_code(), seconds);
  if (!options_.log_requests) return;  // the detail is only formatted for the log
  const std::string_view name = MethodName(method);
  // Names in the detail passed CheckPlanRequestNames (or the call was refused, and they are
  // logged as sent); error messages repeat parameter values: both escaped, one line per call.
  if (status.ok()) {
    spdlog::info("{} {} code=OK elapsed_ms={:.1f}", name, LogEscape(detail()), seconds * 1e3);
  } else {
    spdlog::info("{} {} code={} elapsed_ms={:.1f} error=\"{}\"", name, LogEscape(detail()),
                 CodeName(status.error_code()), seconds * 1e3, LogEscape(status.error_message()));
  }
}

grpc::ServerUnaryReactor* PlannerService::Plan(grpc::CallbackServerContext* ctx,
                                               const v1::PlanRequest* request,
                                               v1::PlanResponse* response) {
  auto job = std::make_shared<PlanJob>();
  job->received = Clock::now();
  metrics_->RpcStarted(Method::kPlan);
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  grpc::Status status = Prepare(*ctx, *request, job.get());
  if (status.ok()) {
    status = Submit(
        *ctx, job.get(),
        [this, ctx, request, response, reactor, job](WorkerPool::Slot& slot) {
          const grpc::Status s = RunPlan(*job, *ctx, {}, response);
          Finished(Method::kPlan, s, job->received,
                   [&] { return DescribePlan(*request, *job, response); });
          slot.Release();  // before the reply: the client's next call must find the slot free
          reactor->Finish(s);
        },
        [this, request, reactor, job](const grpc::Status& s) {
          Finished(Method::kPlan, s, job->received,
                   [&] { return DescribePlan(*request, *job, nullptr); });
          reactor->Finish(s);
        });
    if (status.ok()) return reactor;
  }
  Finished(Method::kPlan, status, job->received,
           [&] { return DescribePlan(*request, *job, nullptr); });
  reactor->Finish(status);
  return reactor;
}

grpc::ServerWriteReactor<v1::PlanProgress>* PlannerService::PlanStream(
    grpc::CallbackServerContext* ctx, const v1::PlanRequest* request) {
  return new PlanStreamReactor(this, ctx, request);
}

grpc::Status PlannerService::DoPredict(const v1::PredictRequest& request,
                                       v1::PredictResponse* response) {
  const std::shared_ptr<const Catalog> catalog = catalog_.load();
  if (catalog == nullptr || draining_.load()) return Unavailable();
  absl::Status bounds = CheckPredictRequestBounds(request);
  if (bounds.ok()) bounds = CheckPredictRequestNames(request);
  if (!bounds.ok()) return ToGrpcStatus(bounds);
  const ModelEntry* model = catalog->FindModel(request.model());
  if (model == nullptr) {
    return ToGrpcStatus(absl::NotFoundError(absl::StrFormat(
        "model \"%s\" is not loaded (ListModels names the loaded models)", request.model())));
  }
  if (request.queries_size() > options_.max_predict_queries) {
    return ToGrpcStatus(absl::InvalidArgumentError(
        absl::StrFormat("queries has %d entries; at most %d per request", request.queries_size(),
                        options_.max_predict_queries)));
  }
  const learn::Controller& controller = *model->controller;
  const dynamics::Robot& robot = controller.robot();
  const size_t n = request.queries_size();
  std::vector<dynamics::State> from(n), waypoints(n);
  for (size_t i = 0; i < n; ++i) {
    // The "queries[i]." prefix is added only on error (no string work per valid query).
    auto in_query = [i](const absl::Status& st) {
      return ToGrpcStatus(absl::Status(st.code(), absl::StrCat("queries[", i, "].", st.message())));
    };
    absl::StatusOr<dynamics::State> s = StateFromProto(request.queries(i).state(), robot, "state");
    if (!s.ok()) return in_query(s.status());
    absl::StatusOr<dynamics::State> w =
        StateFromProto(request.queries(i).waypoint(), robot, "waypoint");
    if (!w.ok()) return in_query(w.status());
    from[i] = *s;
    waypoints[i] = *w;
  }
  std::vector<learn::Prediction> predictions(n);
  controller.PredictBatch(from, waypoints, predictions);
  metrics_->ModelQueried(request.model(), QuerySource::kPredict,
                         learn::FeatureNames(robot.system()), RangeCheck(predictions));
  for (size_t i = 0; i < n; ++i) {
    const learn::Prediction& p = predictions[i];
    v1::Prediction* out = response->add_predictions();
    out->mutable_control()->add_values(p.control.left);
    out->mutable_control()->add_values(p.control.right);
    out->set_duration_s(p.steps * robot.step_s());
    const dynamics::State reached = robot.Propagate(from[i], p.control, p.steps);
    StateToProto(reached, robot, out->mutable_reached());
    out->set_position_error_m(dynamics::DistanceE(reached, waypoints[i]));
    out->set_heading_error_rad(dynamics::DistanceR(reached, waypoints[i]));
  }
  return grpc::Status::OK;
}

grpc::ServerUnaryReactor* PlannerService::Predict(grpc::CallbackServerContext* ctx,
                                                  const v1::PredictRequest* request,
                                                  v1::PredictResponse* response) {
  const Clock::time_point received = Clock::now();
  metrics_->RpcStarted(Method::kPredict);
  grpc::Status status;
  if (predicts_.fetch_add(1) >= predict_limit_) {
    metrics_->Rejected(RejectReason::kPredictCapacity);
    status = ToGrpcStatus(absl::ResourceExhaustedError(absl::StrFormat(
        "%d Predict calls are being answered (--max-inflight-predicts); retry with backoff",
        predict_limit_)));
  } else {
    metrics_->inflight_predicts().Increment();
    status = DoPredict(*request, response);
    metrics_->inflight_predicts().Decrement();
  }
  predicts_.fetch_sub(1);
  if (status.ok()) metrics_->PredictServed(SecondsSince(received));
  Finished(Method::kPredict, status, received, [&] {
    return absl::StrFormat("model=%s queries=%d", Clipped(request->model()),
                           request->queries_size());
  });
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  reactor->Finish(status);
  return reactor;
}

grpc::ServerUnaryReactor* PlannerService::ListCatalog(grpc::CallbackServerContext* ctx,
                                                      Method method, const char* noun,
                                                      absl::FunctionRef<int(const Catalog&)> list) {
  const Clock::time_point received = Clock::now();
  metrics_->RpcStarted(method);
  const std::shared_ptr<const Catalog> catalog = catalog_.load();
  const grpc::Status status = catalog == nullptr ? Unavailable() : grpc::Status::OK;
  const int listed = catalog == nullptr ? 0 : list(*catalog);
  Finished(method, status, received, [&] { return absl::StrFormat("%s=%d", noun, listed); });
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  reactor->Finish(status);
  return reactor;
}

grpc::ServerUnaryReactor* PlannerService::ListMaps(grpc::CallbackServerContext* ctx,
                                                   const v1::ListMapsRequest*,
                                                   v1::ListMapsResponse* response) {
  return ListCatalog(ctx, Method::kListMaps, "maps", [response](const Catalog& catalog) {
    for (const auto& [name, entry] : catalog.maps()) *response->add_maps() = entry.info;
    return response->maps_size();
  });
}

grpc::ServerUnaryReactor* PlannerService::ListModels(grpc::CallbackServerContext* ctx,
                                                     const v1::ListModelsRequest*,
                                                     v1::ListModelsResponse* response) {
  return ListCatalog(ctx, Method::kListModels, "models", [response](const Catalog& catalog) {
    for (const auto& [name, entry] : catalog.models()) *response->add_models() = entry.info;
    return response->models_size();
  });
}

}  // namespace lcplan::server
