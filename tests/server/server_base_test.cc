// Unit tests of the server's building blocks: worker pool / admission, budgets, status mapping,
// metrics exposition.
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>
#include <thread>
#include <vector>

#include "absl/time/time.h"
#include "gtest/gtest.h"
#include "prometheus/text_serializer.h"
#include "server/budget.h"
#include "server/metrics.h"
#include "server/status.h"
#include "server/worker_pool.h"

namespace lcplan::server {
namespace {

using std::chrono::milliseconds;

TEST(WorkerPoolTest, RefusesBeyondCapacityAndFreesSlots) {
  WorkerPool pool(2);
  std::atomic<bool> release{false};
  std::atomic<int> ran{0};
  auto blocker = [&](WorkerPool::Slot&) {
    while (!release.load()) std::this_thread::sleep_for(milliseconds(1));
    ++ran;
  };
  ASSERT_TRUE(pool.TrySubmit(blocker));
  ASSERT_TRUE(pool.TrySubmit(blocker));
  EXPECT_FALSE(pool.TrySubmit(blocker)) << "a third task must be refused, not queued";
  EXPECT_EQ(pool.busy(), 2);
  release = true;
  ASSERT_TRUE(pool.WaitIdle(5000));
  EXPECT_EQ(ran.load(), 2);
  EXPECT_TRUE(pool.TrySubmit([&](WorkerPool::Slot&) { ++ran; }));
  ASSERT_TRUE(pool.WaitIdle(5000));
  EXPECT_EQ(ran.load(), 3);
}

TEST(WorkerPoolTest, ReleasedSlotAdmitsTheNextTaskWhileTheFirstEnds) {
  WorkerPool pool(1);
  std::atomic<bool> released{false}, finish{false}, second_ran{false};
  ASSERT_TRUE(pool.TrySubmit([&](WorkerPool::Slot& slot) {
    slot.Release();
    slot.Release();  // idempotent
    released = true;
    while (!finish.load()) std::this_thread::sleep_for(milliseconds(1));
  }));
  while (!released.load()) std::this_thread::sleep_for(milliseconds(1));
  EXPECT_EQ(pool.busy(), 0);
  ASSERT_TRUE(pool.TrySubmit([&](WorkerPool::Slot&) { second_ran = true; }));
  EXPECT_FALSE(pool.TrySubmit([](WorkerPool::Slot&) {})) << "capacity is still 1";
  finish = true;
  ASSERT_TRUE(pool.WaitIdle(5000));
  while (!second_ran.load()) std::this_thread::sleep_for(milliseconds(1));
}

TEST(WorkerPoolTest, CloseRefusesNewTasks) {
  WorkerPool pool(1);
  pool.Close();
  EXPECT_FALSE(pool.TrySubmit([](WorkerPool::Slot&) {}));
  EXPECT_TRUE(pool.WaitIdle(0));
}

TEST(WorkerPoolTest, WaitIdleTimesOutWhileBusy) {
  WorkerPool pool(1);
  std::atomic<bool> release{false};
  ASSERT_TRUE(pool.TrySubmit([&](WorkerPool::Slot&) {
    while (!release.load()) std::this_thread::sleep_for(milliseconds(1));
  }));
  EXPECT_FALSE(pool.WaitIdle(20));
  release = true;
  EXPECT_TRUE(pool.WaitIdle(5000));
}

// A task that may wait for a slot, recording how its wait ended.
struct WaitProbe {
  std::atomic<bool> ran{false};
  std::atomic<bool> waited{false};
  std::atomic<int> refusals{0};
  std::atomic<int> why{-1};
  bool Ended() const { return ran.load() || refusals.load() > 0; }
};

WorkerPool::Submitted SubmitProbe(WorkerPool& pool, WaitProbe* probe, absl::Duration max_wait,
                                  std::function<bool()> cancelled = {}) {
  WorkerPool::Admission admission;
  admission.max_wait = max_wait;
  admission.cancelled = std::move(cancelled);
  admission.refused = [probe](WorkerPool::Refusal why) {
    probe->why = static_cast<int>(why);
    ++probe->refusals;
  };
  return pool.Submit(
      [probe](WorkerPool::Slot& slot) {
        probe->waited = slot.waited().has_value();
        probe->ran = true;
      },
      std::move(admission));
}

// Polls `done` every millisecond, at most `limit_ms` (a bound, not a timing).
bool PollUntil(const std::function<bool()>& done, int limit_ms) {
  for (int i = 0; i < limit_ms && !done(); ++i) std::this_thread::sleep_for(milliseconds(1));
  return done();
}

// Holds its slot until `release` is set.
WorkerPool::Task Blocker(std::atomic<bool>* release) {
  return [release](WorkerPool::Slot&) {
    while (!release->load()) std::this_thread::sleep_for(milliseconds(1));
  };
}

TEST(WorkerPoolTest, AWaitingTaskGetsTheSlotThatFrees) {
  WorkerPool pool(1);
  std::atomic<bool> release{false};
  ASSERT_TRUE(pool.TrySubmit(Blocker(&release)));
  WaitProbe probe;
  ASSERT_EQ(SubmitProbe(pool, &probe, absl::Seconds(60)), WorkerPool::Submitted::kWaiting);
  EXPECT_EQ(pool.waiting(), 1);
  EXPECT_FALSE(probe.Ended());
  release = true;
  ASSERT_TRUE(PollUntil([&] { return probe.Ended(); }, 10000));
  EXPECT_TRUE(probe.ran.load());
  EXPECT_TRUE(probe.waited.load()) << "the slot reports the wait";
  EXPECT_EQ(probe.refusals.load(), 0);
  EXPECT_TRUE(pool.WaitIdle(5000));
}

TEST(WorkerPoolTest, AtMostCapacityTasksWaitAndTheRestAreRefusedAtOnce) {
  WorkerPool pool(2);
  std::atomic<bool> release{false};
  ASSERT_TRUE(pool.TrySubmit(Blocker(&release)));
  ASSERT_TRUE(pool.TrySubmit(Blocker(&release)));
  WaitProbe a, b, c;
  EXPECT_EQ(SubmitProbe(pool, &a, absl::Seconds(60)), WorkerPool::Submitted::kWaiting);
  EXPECT_EQ(SubmitProbe(pool, &b, absl::Seconds(60)), WorkerPool::Submitted::kWaiting);
  EXPECT_EQ(SubmitProbe(pool, &c, absl::Seconds(60)), WorkerPool::Submitted::kRefused);
  EXPECT_EQ(c.refusals.load(), 0) << "a task refused at once gets no callback";
  EXPECT_EQ(pool.waiting(), 2);
  EXPECT_FALSE(pool.TrySubmit([](WorkerPool::Slot&) {})) << "no wait: refused at once";
  release = true;
  ASSERT_TRUE(PollUntil([&] { return a.Ended() && b.Ended(); }, 10000));
  EXPECT_TRUE(a.ran.load() && b.ran.load());
  EXPECT_TRUE(pool.WaitIdle(5000));
}

TEST(WorkerPoolTest, AWaitEndsAtItsLimit) {
  WorkerPool pool(1);
  std::atomic<bool> release{false};
  ASSERT_TRUE(pool.TrySubmit(Blocker(&release)));
  WaitProbe probe;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(SubmitProbe(pool, &probe, absl::Milliseconds(30)), WorkerPool::Submitted::kWaiting);
  ASSERT_TRUE(PollUntil([&] { return probe.Ended(); }, 10000));
  const double waited_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(probe.ran.load());
  EXPECT_EQ(probe.refusals.load(), 1);
  EXPECT_EQ(probe.why.load(), static_cast<int>(WorkerPool::Refusal::kTimedOut));
  EXPECT_GE(waited_ms, 29.0) << "not before its limit";
  EXPECT_EQ(pool.waiting(), 0);
  release = true;
  EXPECT_TRUE(pool.WaitIdle(5000));
  EXPECT_FALSE(probe.ran.load()) << "a refused task never runs";
}

TEST(WorkerPoolTest, ACancelledWaitEndsLongBeforeItsLimit) {
  WorkerPool pool(1);
  std::atomic<bool> release{false};
  ASSERT_TRUE(pool.TrySubmit(Blocker(&release)));
  std::atomic<bool> cancelled{false};
  WaitProbe probe;
  ASSERT_EQ(SubmitProbe(pool, &probe, absl::Seconds(600), [&] { return cancelled.load(); }),
            WorkerPool::Submitted::kWaiting);
  cancelled = true;
  ASSERT_TRUE(PollUntil([&] { return probe.Ended(); }, 30000));
  EXPECT_EQ(probe.why.load(), static_cast<int>(WorkerPool::Refusal::kCancelled));
  release = true;
  EXPECT_TRUE(pool.WaitIdle(5000));
  EXPECT_FALSE(probe.ran.load());
}

TEST(WorkerPoolTest, CloseRefusesWaitingTasks) {
  WorkerPool pool(1);
  std::atomic<bool> release{false};
  ASSERT_TRUE(pool.TrySubmit(Blocker(&release)));
  WaitProbe probe;
  ASSERT_EQ(SubmitProbe(pool, &probe, absl::Seconds(600)), WorkerPool::Submitted::kWaiting);
  pool.Close();
  ASSERT_TRUE(PollUntil([&] { return probe.Ended(); }, 30000));
  EXPECT_EQ(probe.why.load(), static_cast<int>(WorkerPool::Refusal::kClosed));
  WaitProbe late;
  EXPECT_EQ(SubmitProbe(pool, &late, absl::Seconds(600)), WorkerPool::Submitted::kRefused);
  release = true;
  EXPECT_TRUE(pool.WaitIdle(5000));
  EXPECT_FALSE(probe.ran.load());
}

// The budget tests' clock: a fixed instant, so every expected budget is exact.
const std::chrono::system_clock::time_point kNow{std::chrono::hours(24 * 365 * 56)};

TEST(BudgetTest, SmallestTermWins) {
  const auto far = std::chrono::system_clock::time_point::max();
  EffectiveBudget b = ComputeBudget(500, 1000, 10, far, kNow);
  EXPECT_EQ(b.limit, BudgetLimit::kRequest);
  EXPECT_DOUBLE_EQ(b.budget_ms, 500);
  b = ComputeBudget(5000, 1000, 10, far, kNow);
  EXPECT_EQ(b.limit, BudgetLimit::kServerMax);
  EXPECT_DOUBLE_EQ(b.budget_ms, 1000);
  b = ComputeBudget(5000, 10000, 10, kNow + milliseconds(200), kNow);
  EXPECT_EQ(b.limit, BudgetLimit::kDeadline);
  EXPECT_NEAR(b.budget_ms, 200 - 10 - TimeoutRoundingMs(200), 1e-6);
}

// gRPC C-core's grpc-timeout encoding, written out independently: the timeout in whole ms
// rounded up to three significant figures.
double SentTimeoutMs(double client_ms) {
  double step = 1;
  while (client_ms >= 1000 * step) step *= 10;
  return std::ceil(client_ms / step) * step;
}

// For client timeouts from 1 ms to 1000 s (including just past each step boundary, where the
// rounding is largest), measured from a clock up to 1 ms stale, and up to 1 % of transit time
// spent before the server looks: the allowance covers the whole rounding, and costs at most
// about 1 % of the time left.
TEST(BudgetTest, RoundingAllowanceCoversTheTimeoutHeaderAtEveryLength) {
  std::vector<double> timeouts_ms = {1,    50,     299.5,   999.2, 1000.2, 1005,  1200,     2000,
                                     2345, 9990.5, 10000.5, 10050, 59999,  60000, 100000.5, 999999};
  for (double t = 1.0; t < 1e6; t *= 1.37) timeouts_ms.push_back(t);
  for (double true_ms : timeouts_ms) {
    const double sent_ms = SentTimeoutMs(std::ceil(true_ms + 1.0));  // stale clock: +1 ms
    for (double transit_ms : {0.0, 0.5, sent_ms * 0.01}) {
      const double left_ms = sent_ms - transit_ms;
      EXPECT_GE(TimeoutRoundingMs(left_ms), sent_ms - true_ms)
          << "timeout " << true_ms << " ms sent as " << sent_ms << " ms";
      EXPECT_LE(TimeoutRoundingMs(left_ms), left_ms * 0.011 + 2.0) << left_ms;
    }
  }
}

TEST(BudgetTest, DeadlineTermSubtractsMarginAndRounding) {
  // A 2 s call arrives announcing 2010 ms (its 2001 ms timeout rounded up to 10 ms).
  const EffectiveBudget b = ComputeBudget(60000, 60000, 10, kNow + milliseconds(2010), kNow);
  EXPECT_EQ(b.limit, BudgetLimit::kDeadline);
  EXPECT_NEAR(b.budget_ms, 2010 - 10 - 11, 1e-6);
  EXPECT_LT(b.budget_ms + 10, 2000);
}

TEST(BudgetTest, MarginFractionGrowsWithTheTimeLeft) {
  const EffectiveBudget b = ComputeBudget(60000, 60000, 10, kNow + milliseconds(60000), kNow, 0.02);
  EXPECT_EQ(b.limit, BudgetLimit::kDeadline);
  EXPECT_NEAR(b.budget_ms, 60000 - 10 - 1200 - 101, 1e-6);
}

TEST(BudgetTest, DeadlineInsideMarginLeavesNothing) {
  EXPECT_LE(ComputeBudget(100, 1000, 10, kNow + milliseconds(10), kNow).budget_ms, 0.0);
  EXPECT_LE(ComputeBudget(100, 1000, 10, kNow + milliseconds(5), kNow).budget_ms, 0.0);
  EXPECT_LE(ComputeBudget(100, 1000, 10, kNow - milliseconds(5), kNow).budget_ms, 0.0);
}

TEST(BudgetTest, RecentLatenessComesOffTheDeadlineTermOnly) {
  // 50 ms left: 50 - 10 - 2 ms rounding = 38 ms usable, less 15 ms of recent lateness.
  const auto deadline = kNow + milliseconds(50);
  EffectiveBudget b = ComputeBudget(60000, 60000, 10, deadline, kNow, 0.0, 15.0);
  EXPECT_EQ(b.limit, BudgetLimit::kDeadline);
  EXPECT_NEAR(b.budget_ms, 38 - 15, 1e-6);
  // Never more than half of what the fixed terms leave, and an early answer (< 0) adds nothing.
  EXPECT_NEAR(ComputeBudget(60000, 60000, 10, deadline, kNow, 0.0, 30.0).budget_ms, 19, 1e-6);
  EXPECT_NEAR(ComputeBudget(60000, 60000, 10, deadline, kNow, 0.0, -5.0).budget_ms, 38, 1e-6);
  // A budget the request or the server sets is untouched: lateness only guards the deadline.
  b = ComputeBudget(20, 60000, 10, deadline, kNow, 0.0, 15.0);
  EXPECT_EQ(b.limit, BudgetLimit::kRequest);
  EXPECT_DOUBLE_EQ(b.budget_ms, 20);
  b = ComputeBudget(500, 1000, 10, std::chrono::system_clock::time_point::max(), kNow, 0.0, 15.0);
  EXPECT_DOUBLE_EQ(b.budget_ms, 500);
}

TEST(LatenessTrackerTest, MarginIsTheLargestRecentLateness) {
  using Clock = LatenessTracker::Clock;
  const Clock::time_point t0 = Clock::now();
  LatenessTracker tracker;
  EXPECT_DOUBLE_EQ(tracker.MarginMs(t0), 0.0);
  tracker.Record(3.0, t0);
  tracker.Record(12.5, t0 + milliseconds(1));
  tracker.Record(-4.0, t0 + milliseconds(2));  // early: counts as 0
  tracker.Record(5.0, t0 + milliseconds(3));
  EXPECT_DOUBLE_EQ(tracker.MarginMs(t0 + milliseconds(4)), 12.5);
}

TEST(LatenessTrackerTest, OldSamplesAgeOutOfTheWindow) {
  using Clock = LatenessTracker::Clock;
  const Clock::time_point t0 = Clock::now();
  LatenessTracker tracker;
  tracker.Record(20.0, t0);
  tracker.Record(4.0, t0 + LatenessTracker::kWindow / 2);
  EXPECT_DOUBLE_EQ(tracker.MarginMs(t0 + LatenessTracker::kWindow), 20.0);
  EXPECT_DOUBLE_EQ(tracker.MarginMs(t0 + LatenessTracker::kWindow + milliseconds(1)), 4.0);
  EXPECT_DOUBLE_EQ(tracker.MarginMs(t0 + 2 * LatenessTracker::kWindow), 0.0);
}

TEST(LatenessTrackerTest, OnlyTheLastSamplesCount) {
  using Clock = LatenessTracker::Clock;
  const Clock::time_point t0 = Clock::now();
  LatenessTracker tracker;
  tracker.Record(30.0, t0);
  for (int i = 1; i <= LatenessTracker::kSamples - 1; ++i) tracker.Record(1.0, t0);
  EXPECT_DOUBLE_EQ(tracker.MarginMs(t0), 30.0);
  tracker.Record(2.0, t0);  // overwrites the 30 ms sample, the oldest
  EXPECT_DOUBLE_EQ(tracker.MarginMs(t0), 2.0);
}

TEST(StatusTest, CodesAndMessagesCarryOver) {
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
  const grpc::Status s = ToGrpcStatus(absl::InvalidArgumentError("start.x_m is NaN"));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "start.x_m is NaN");
  EXPECT_EQ(ToGrpcStatus(absl::NotFoundError("m")).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(ToGrpcStatus(absl::ResourceExhaustedError("m")).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(ToGrpcStatus(absl::DeadlineExceededError("m")).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_EQ(ToGrpcStatus(absl::InternalError("m")).error_code(), grpc::StatusCode::INTERNAL);
}

TEST(MetricsTest, ExposesTheIssueNamesWithZeroSeries) {
  ServiceMetrics m;
  m.RpcStarted(Method::kPlan);
  m.RpcHandled(Method::kPlan, grpc::StatusCode::RESOURCE_EXHAUSTED, 0.001);
  m.Rejected(RejectReason::kCapacity);
  m.PlanFinished("exact_solution", 1234, 0.05, 88.5);
  m.PredictServed(0.0001);
  m.inflight_plans().Increment();
  std::ostringstream out;
  prometheus::TextSerializer().Serialize(out, m.registry()->Collect());
  const std::string text = out.str();
  for (const char* name :
       {"grpc_server_started_total", "grpc_server_handled_total", "grpc_server_handling_seconds",
        "lcplan_plan_iterations", "lcplan_first_solution_seconds", "lcplan_solution_cost_seconds",
        "lcplan_plan_outcomes_total", "lcplan_inflight_plans", "lcplan_rejected_total",
        "lcplan_predict_seconds"}) {
    EXPECT_NE(text.find(std::string("# TYPE ") + name), std::string::npos) << name;
  }
  EXPECT_NE(text.find("grpc_code=\"ResourceExhausted\",grpc_method=\"Plan\""), std::string::npos);
  EXPECT_NE(text.find("grpc_code=\"DeadlineExceeded\",grpc_method=\"PlanStream\""),
            std::string::npos)
      << "every method x code series exists at zero";
  EXPECT_NE(text.find("lcplan_rejected_total{reason=\"capacity\"} 1"), std::string::npos);
  EXPECT_NE(text.find("lcplan_plan_outcomes_total{outcome=\"goal_invalid\"} 0"), std::string::npos);
  EXPECT_EQ(m.handled_count(Method::kPlan, grpc::StatusCode::RESOURCE_EXHAUSTED), 1.0);
  EXPECT_EQ(m.inflight_plans().Value(), 1.0);
}

TEST(MetricsTest, CodeNames) {
  EXPECT_EQ(GoCodeName(grpc::StatusCode::CANCELLED), "Canceled");
  EXPECT_EQ(CodeName(grpc::StatusCode::CANCELLED), "CANCELLED");
  EXPECT_EQ(GoCodeName(grpc::StatusCode::UNAVAILABLE), "Unavailable");
}

}  // namespace
}  // namespace lcplan::server
