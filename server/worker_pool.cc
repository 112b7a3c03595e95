#include "server/worker_pool.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <utility>

#include "absl/time/clock.h"

namespace lcplan::server {

WorkerPool::WorkerPool(int threads) {
  threads_.reserve(threads);
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { Run(); });
  admission_thread_ = std::thread([this] { Admit(); });
}

WorkerPool::~WorkerPool() {
  {
    sync::MutexLock lock(&mu_);
    closed_ = true;  // the admission thread drops every waiting task
    changed_.SignalAll();
    while (!Idle()) changed_.Wait();
    stopping_ = true;
    changed_.SignalAll();
  }
  for (std::thread& t : threads_) t.join();
  admission_thread_.join();
}

void WorkerPool::Slot::Release() {
  if (released_) return;
  released_ = true;
  pool_->ReleaseSlot();
}

void WorkerPool::StartLocked(Task task, std::optional<absl::Duration> waited) {
  tasks_.push_back({std::move(task), waited});
}

void WorkerPool::ReleaseSlot() {
  sync::MutexLock lock(&mu_);
  changed_.SignalAll();  // whichever way the slot goes, busy_ or the queues change
  const absl::Time now = absl::Now();
  // The slot passes to the oldest waiter still wanting it; the others are the admission
  // thread's to drop.
  for (auto it = waiting_.begin(); it != waiting_.end(); ++it) {
    const bool cancelled = it->admission.cancelled && it->admission.cancelled();
    if (closed_ || cancelled || now >= it->until) continue;
    StartLocked(std::move(it->task), now - it->since);
    waiting_.erase(it);
    return;  // busy_ unchanged: the slot changed hands
  }
  --busy_;
}

WorkerPool::Submitted WorkerPool::Submit(Task task, Admission admission) {
  sync::MutexLock lock(&mu_);
  if (closed_) return Submitted::kRefused;
  if (busy_ < capacity()) {
    ++busy_;
    StartLocked(std::move(task), std::nullopt);
    changed_.SignalAll();
    return Submitted::kRunning;
  }
  if (admission.max_wait <= absl::ZeroDuration() ||
      static_cast<int>(waiting_.size()) >= capacity()) {
    return Submitted::kRefused;
  }
  const absl::Time now = absl::Now();
  const absl::Duration max_wait = admission.max_wait;
  waiting_.push_back({std::move(task), std::move(admission), now, now + max_wait});
  changed_.SignalAll();
  return Submitted::kWaiting;
}

std::vector<WorkerPool::Dropped> WorkerPool::TakeDroppedLocked(absl::Time now) {
  std::vector<Dropped> dropped;
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    std::optional<Refusal> why;
    if (closed_) {
      why = Refusal::kClosed;
    } else if (it->admission.cancelled && it->admission.cancelled()) {
      why = Refusal::kCancelled;
    } else if (now >= it->until) {
      why = Refusal::kTimedOut;
    }
    if (!why.has_value()) {
      ++it;
      continue;
    }
    dropped.push_back({std::move(it->admission.refused), *why});
    it = waiting_.erase(it);
  }
  return dropped;
}

absl::Time WorkerPool::NextAdmissionCheckLocked(absl::Time now) const {
  absl::Time next = now + kCancelPoll;
  for (const Waiter& w : waiting_) next = std::min(next, w.until);
  return next;
}

void WorkerPool::Admit() {
  mu_.Lock();
  for (;;) {
    while (!HasWaitersOrStopping()) changed_.Wait();
    if (stopping_) break;  // the destructor saw no waiters before it set stopping_
    // absl::Time is wall-clock time, so the check time is a system_clock deadline.
    const auto check = absl::ToChronoTime(NextAdmissionCheckLocked(absl::Now()));
    while (!ClosedWithWaiters() && changed_.WaitUntil(check)) {
    }
    std::vector<Dropped> dropped = TakeDroppedLocked(absl::Now());
    if (dropped.empty()) continue;
    changed_.SignalAll();  // waiting_ shrank: the pool may be idle now
    mu_.Unlock();
    for (Dropped& d : dropped) d.refused(d.why);
    dropped.clear();  // the callbacks' captures go before the lock is taken again
    mu_.Lock();
  }
  mu_.Unlock();
}

void WorkerPool::Close() {
  sync::MutexLock lock(&mu_);
  closed_ = true;
  changed_.SignalAll();
}

bool WorkerPool::WaitIdle(int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  sync::MutexLock lock(&mu_);
  while (!Idle()) {
    if (!changed_.WaitUntil(deadline)) return Idle();
  }
  return true;
}

int WorkerPool::busy() const {
  sync::MutexLock lock(&mu_);
  return busy_;
}

int WorkerPool::waiting() const {
  sync::MutexLock lock(&mu_);
  return static_cast<int>(waiting_.size());
}

void WorkerPool::Run() {
  for (;;) {
    Queued next;
    {
      sync::MutexLock lock(&mu_);
      while (!HasWorkOrStopping()) changed_.Wait();
      if (tasks_.empty()) return;  // stopping_ and nothing left
      next = std::move(tasks_.front());
      tasks_.pop_front();
    }
    Slot slot(this, next.waited);
    next.task(slot);
    next.task = nullptr;  // drop captures before the slot is freed
    slot.Release();
  }
}

}  // namespace lcplan::server
