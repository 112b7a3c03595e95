#include "client/load.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "grpcpp/alarm.h"

#include "client/json.h"
#include "client/requests.h"
#include "lcplan/sync/mutex.h"

namespace lcplan::client {
namespace {

using Clock = std::chrono::steady_clock;

double MsBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

bool Retryable(grpc::StatusCode code) {
  return code == grpc::StatusCode::UNAVAILABLE || code == grpc::StatusCode::RESOURCE_EXHAUSTED;
}

// One run's state. Shared (std::shared_ptr) by RunLoad and every call in flight: the last call's
// callback may still be releasing mu_ when Run() has seen outstanding_ reach 0 and returned, so the
// state lives until that callback lets go of it.
class LoadRun : public std::enable_shared_from_this<LoadRun> {
 public:
  LoadRun(v1::Planner::Stub* stub, const LoadOptions& options) : stub_(stub), options_(options) {}

  LoadReport Run() {
    start_ = Clock::now();
    end_ = start_ + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(options_.duration_s));
    std::thread progress;
    if (options_.progress) progress = std::thread([this] { ProgressLoop(); });
    if (options_.rate_rps > 0) {
      OpenLoop();
    } else {
      ClosedLoop();
    }
    {
      sync::MutexLock lock(&mu_);
      while (!AllDoneLocked()) changed_.Wait();
      finished_ = true;
      changed_.SignalAll();
    }
    if (progress.joinable()) progress.join();
    sync::MutexLock lock(&mu_);
    return ReportLocked();
  }

 private:
  // One call, over its attempts. Owned by the run from Issue to its last OnDone.
  struct Call {
    std::unique_ptr<grpc::ClientContext> ctx;        // a fresh one per attempt
    std::chrono::system_clock::time_point deadline;  // of the whole call, all attempts
    int attempts = 0;
    std::vector<std::unique_ptr<grpc::Alarm>> backoffs;  // one per retry, kept to the end
    Clock::time_point intended;
    v1::PlanRequest plan_request;
    v1::PlanResponse plan_response;
    v1::PredictResponse predict_response;
    v1::ListModelsRequest list_request;
    v1::ListModelsResponse list_response;
  };

  bool AllDoneLocked() const REQUIRES(mu_) { return outstanding_ == 0 && dispatch_done_; }

  bool MayIssueLocked(Clock::time_point now) const REQUIRES(mu_) {
    if (options_.count > 0 && issued_ >= options_.count) return false;
    if (options_.duration_s > 0 && now >= end_) return false;
    return true;
  }

  void ClosedLoop() {
    std::vector<uint64_t> first;
    {
      sync::MutexLock lock(&mu_);
      for (int k = 0; k < options_.concurrency && MayIssueLocked(Clock::now()); ++k) {
        first.push_back(issued_++);
        ++outstanding_;
      }
      dispatch_done_ = true;  // completions keep the loop going
      changed_.SignalAll();
    }
    for (uint64_t i : first) Issue(i, Clock::now());
  }

  void OpenLoop() {
    const auto period = std::chrono::duration<double>(1.0 / options_.rate_rps);
    for (uint64_t i = 0;; ++i) {
      const Clock::time_point due =
          start_ + std::chrono::duration_cast<Clock::duration>(period * static_cast<double>(i));
      {
        sync::MutexLock lock(&mu_);
        if (!MayIssueLocked(due)) break;
      }
      std::this_thread::sleep_until(due);
      {
        sync::MutexLock lock(&mu_);
        if (outstanding_ >= kMaxOutstanding) {
          ++issued_;
          ++skipped_;
          continue;
        }
        ++issued_;
        ++outstanding_;
      }
      Issue(i, due);
    }
    sync::MutexLock lock(&mu_);
    dispatch_done_ = true;
    changed_.SignalAll();
  }

  // Starts call `index`, due at `intended`; the call holds a reference to this run until its
  // callback returns.
  void Issue(uint64_t index, Clock::time_point intended) {
    auto* call = new Call;
    call->intended = intended;
    double deadline_ms = options_.deadline_ms;
    if (options_.rpc == LoadRpc::kPlan) {
      call->plan_request = options_.plan_request(index);
      deadline_ms += call->plan_request.budget_ms();
    }
    call->deadline = std::chrono::system_clock::now() +
                     std::chrono::microseconds(static_cast<int64_t>(deadline_ms * 1e3));
    Send(call);
  }

  // Sends the next attempt of `call` under its deadline.
  void Send(Call* call) {
    ++call->attempts;
    call->ctx = std::make_unique<grpc::ClientContext>();
    call->ctx->set_deadline(call->deadline);
    auto done = [self = shared_from_this(), call](grpc::Status status) {
      self->OnDone(call, std::move(status));
    };
    switch (options_.rpc) {
      case LoadRpc::kPredict:
        call->predict_response.Clear();
        stub_->async()->Predict(call->ctx.get(), &options_.predict, &call->predict_response, done);
        break;
      case LoadRpc::kPlan:
        call->plan_response.Clear();
        stub_->async()->Plan(call->ctx.get(), &call->plan_request, &call->plan_response, done);
        break;
      case LoadRpc::kListModels:
        call->list_response.Clear();
        stub_->async()->ListModels(call->ctx.get(), &call->list_request, &call->list_response,
                                   done);
        break;
    }
  }

  // Schedules the next attempt when `status` is a refusal worth retrying and the call's deadline
  // leaves time after the backoff; false when the call is over.
  bool MaybeRetry(Call* call, const grpc::Status& status) {
    if (!Retryable(status.error_code()) || call->attempts >= options_.max_attempts) return false;
    const double base_ms = std::min(
        kRetryMaxBackoffMs, kRetryFirstBackoffMs * std::pow(2.0, std::min(call->attempts - 1, 20)));
    double factor = 0.5;
    {
      sync::MutexLock lock(&mu_);
      factor = std::uniform_real_distribution<double>(0.5, 1.0)(rng_);
      ++retries_;
    }
    const auto at = std::chrono::system_clock::now() +
                    std::chrono::microseconds(static_cast<int64_t>(base_ms * factor * 1e3));
    if (at >= call->deadline) {
      sync::MutexLock lock(&mu_);
      --retries_;
      return false;
    }
    call->backoffs.push_back(std::make_unique<grpc::Alarm>());
    call->backoffs.back()->Set(at, [self = shared_from_this(), call](bool) { self->Send(call); });
    return true;
  }

  void OnDone(Call* call, grpc::Status status) {
    if (MaybeRetry(call, status)) return;
    const Clock::time_point now = Clock::now();
    CallRecord r;
    r.latency_ms = MsBetween(call->intended, now);
    r.code = status.error_code();
    r.attempts = call->attempts;
    if (!status.ok()) r.error = StatusLine(status);
    if (options_.rpc == LoadRpc::kPlan) {
      r.budget_ms = call->plan_request.budget_ms();
      if (status.ok()) {
        r.outcome = call->plan_response.outcome();
        r.cost_s = call->plan_response.statistics().cost_s();
        r.iterations = call->plan_response.statistics().iterations();
      }
    }
    delete call;
    bool again = false;
    uint64_t next = 0;
    {
      sync::MutexLock lock(&mu_);
      records_.push_back(std::move(r));
      last_done_ = now;
      --outstanding_;
      changed_.SignalAll();
      if (options_.rate_rps <= 0 && MayIssueLocked(now)) {
        next = issued_++;
        ++outstanding_;
        again = true;
      }
    }
    if (again) Issue(next, Clock::now());
  }

  void ProgressLoop() {
    const bool tty = isatty(STDERR_FILENO) != 0;
    sync::MutexLock lock(&mu_);
    for (;;) {
      const Clock::time_point until = Clock::now() + std::chrono::milliseconds(500);
      while (!finished_ && changed_.WaitUntil(until)) {
      }
      if (finished_) break;
      const double t = MsBetween(start_, Clock::now()) / 1e3;
      uint64_t errors = skipped_;
      for (const CallRecord& r : records_) errors += r.code != grpc::StatusCode::OK;
      std::fprintf(stderr, "%sload: %.1f s, %zu done, %llu in flight, %.1f rps, %llu errors%s",
                   tty ? "\r" : "", t, records_.size(),
                   static_cast<unsigned long long>(outstanding_),
                   t > 0 ? static_cast<double>(records_.size()) / t : 0.0,
                   static_cast<unsigned long long>(errors), tty ? "   " : "\n");
    }
    if (tty) std::fprintf(stderr, "\n");
  }

  LoadReport ReportLocked() REQUIRES(mu_) {
    LoadReport rep;
    rep.records = std::move(records_);
    rep.count = rep.records.size();
    rep.retries = retries_;
    rep.elapsed_s = rep.count > 0 ? MsBetween(start_, last_done_) / 1e3 : 0.0;
    rep.rps = rep.elapsed_s > 0 ? static_cast<double>(rep.count) / rep.elapsed_s : 0.0;
    std::vector<double> latency, cost, iterations;
    uint64_t solved = 0;
    for (const CallRecord& r : rep.records) {
      latency.push_back(r.latency_ms);
      ++rep.codes[StatusCodeName(r.code)];
      if (r.code != grpc::StatusCode::OK) {
        ++rep.errors[r.error];
        ++rep.failed;
      }
      if (r.code == grpc::StatusCode::OK && options_.rpc == LoadRpc::kPlan) {
        iterations.push_back(static_cast<double>(r.iterations));
        if (r.outcome == v1::OUTCOME_EXACT_SOLUTION) {
          ++solved;
          cost.push_back(r.cost_s);
        }
      }
    }
    if (skipped_ > 0) {
      rep.errors["client: not sent, " + std::to_string(kMaxOutstanding) + " calls outstanding"] =
          skipped_;
      rep.failed += skipped_;
    }
    rep.latency_ms = Summarize(latency);
    rep.plans = options_.rpc == LoadRpc::kPlan;
    rep.solved_share = rep.count > 0 ? static_cast<double>(solved) / rep.count : 0.0;
    rep.cost_s = Summarize(cost);
    rep.iterations = Summarize(iterations);
    return rep;
  }

  v1::Planner::Stub* const stub_;
  const LoadOptions& options_;
  Clock::time_point start_, end_;

  // changed_ is signalled when outstanding_, dispatch_done_ or finished_ changes.
  sync::Mutex mu_;
  sync::CondVar changed_{&mu_};
  uint64_t issued_ GUARDED_BY(mu_) = 0;
  uint64_t outstanding_ GUARDED_BY(mu_) = 0;
  uint64_t skipped_ GUARDED_BY(mu_) = 0;
  uint64_t retries_ GUARDED_BY(mu_) = 0;
  std::mt19937_64 rng_ GUARDED_BY(mu_){std::random_device{}()};  // backoff jitter
  bool dispatch_done_ GUARDED_BY(mu_) = false;
  bool finished_ GUARDED_BY(mu_) = false;
  Clock::time_point last_done_ GUARDED_BY(mu_);
  std::vector<CallRecord> records_ GUARDED_BY(mu_);
};

// The summary's min, mean, p50, p90, p95, p99, p999 and max, each key with `suffix`, into `json`.
void AddSummary(const Summary& s, const std::string& suffix, Json* json) {
  (*json)["min" + suffix] = s.min;
  (*json)["mean" + suffix] = s.mean;
  (*json)["p50" + suffix] = s.p50;
  (*json)["p90" + suffix] = s.p90;
  (*json)["p95" + suffix] = s.p95;
  (*json)["p99" + suffix] = s.p99;
  (*json)["p999" + suffix] = s.p999;
  (*json)["max" + suffix] = s.max;
}

Json DistributionJson(const Summary& s) {
  Json out;
  out["count"] = s.count;
  AddSummary(s, "", &out);
  return out;
}

}  // namespace

std::string CheckLoadOptions(const LoadOptions& o) {
  if (o.count == 0 && o.duration_s <= 0) return "give --count N or --duration-s D (or both)";
  if (o.count > kMaxCount) return "--count is at most " + std::to_string(kMaxCount);
  if (o.duration_s > kMaxDurationS) return "--duration-s is at most 3600";
  if (o.rate_rps <= 0 && (o.concurrency < 1 || o.concurrency > kMaxOutstanding)) {
    return "--concurrency must be in 1.." + std::to_string(kMaxOutstanding);
  }
  if (o.rate_rps > 1e6) return "--rate is at most 1e6";
  if (o.rpc == LoadRpc::kPlan && !o.plan_request) return "no plan request";
  if (o.max_attempts < 1 || o.max_attempts > kMaxAttempts) {
    return "--max-attempts must be in 1.." + std::to_string(kMaxAttempts);
  }
  return "";
}

LoadReport RunLoad(v1::Planner::Stub* stub, const LoadOptions& options) {
  return std::make_shared<LoadRun>(stub, options)->Run();
}

std::string LoadReportJson(const LoadReport& r) {
  Json out;
  out["count"] = r.count;
  out["elapsed_s"] = r.elapsed_s;
  out["rps"] = r.rps;
  AddSummary(r.latency_ms, "_ms", &out);
  out["codes"] = Json::object();
  for (const auto& [code, n] : r.codes) out["codes"][code] = n;
  out["errors"] = Json::object();
  for (const auto& [message, n] : r.errors) out["errors"][message] = n;
  out["retries"] = r.retries;
  out["failed"] = r.failed;
  out["channel_max_attempts"] = r.channel_max_attempts;
  if (r.plans) {
    out["solved_share"] = r.solved_share;
    out["cost_s"] = DistributionJson(r.cost_s);
    out["iterations"] = DistributionJson(r.iterations);
  }
  return JsonLine(out);
}

std::string LoadReportText(const LoadReport& r) {
  char buf[1024];
  std::string out;
  std::snprintf(buf, sizeof(buf),
                "Summary:\n  Count:        %llu\n  Total:        %.2f s\n  Requests/sec: %.1f\n\n"
                "Latency (ms):\n  min %.3f  mean %.3f  p50 %.3f  p90 %.3f  p95 %.3f  p99 %.3f  "
                "p99.9 %.3f  max %.3f\n\nStatus codes:\n",
                static_cast<unsigned long long>(r.count), r.elapsed_s, r.rps, r.latency_ms.min,
                r.latency_ms.mean, r.latency_ms.p50, r.latency_ms.p90, r.latency_ms.p95,
                r.latency_ms.p99, r.latency_ms.p999, r.latency_ms.max);
  out += buf;
  for (const auto& [code, n] : r.codes) {
    std::snprintf(buf, sizeof(buf), "  [%s] %llu\n", code.c_str(),
                  static_cast<unsigned long long>(n));
    out += buf;
  }
  std::snprintf(buf, sizeof(buf),
                "\nRetries: %llu (calls sent again by lcplan load, --max-attempts)\n",
                static_cast<unsigned long long>(r.retries));
  out += buf;
  if (r.channel_max_attempts > 1) {
    std::snprintf(buf, sizeof(buf),
                  "  not counted: the service config's own retries (up to %d attempts of each, "
                  "inside gRPC; the servers count their refusals in lcplan_rejected_total)\n",
                  r.channel_max_attempts);
    out += buf;
  }
  if (!r.errors.empty()) {
    out += "\nErrors:\n";
    for (const auto& [message, n] : r.errors) {
      out += "  [" + std::to_string(n) + "] " + message + "\n";
    }
  }
  if (r.plans) {
    std::snprintf(
        buf, sizeof(buf),
        "\nPlans:\n  solved (exact): %.1f %%\n  cost_s:     min %.1f  p50 %.1f  p90 %.1f  "
        "max %.1f\n  iterations: min %.0f  p50 %.0f  p90 %.0f  max %.0f\n",
        r.solved_share * 100, r.cost_s.min, r.cost_s.p50, r.cost_s.p90, r.cost_s.max,
        r.iterations.min, r.iterations.p50, r.iterations.p90, r.iterations.max);
    out += buf;
  }
  return out;
}

}  // namespace lcplan::client
