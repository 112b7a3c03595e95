#include "server/worker_pool.h"

#include <utility>

#include "absl/time/time.h"

namespace lcplan::server {

WorkerPool::WorkerPool(int threads) {
  threads_.reserve(threads);
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { Run(); });
}

WorkerPool::~WorkerPool() {
  {
    absl::MutexLock lock(&mu_);
    closed_ = true;
    mu_.Await(absl::Condition(this, &WorkerPool::Idle));
    stopping_ = true;
  }
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::Slot::Release() {
  if (released_) return;
  released_ = true;
  pool_->ReleaseSlot();
}

void WorkerPool::ReleaseSlot() {
  absl::MutexLock lock(&mu_);
  --busy_;
}

bool WorkerPool::TrySubmit(Task task) {
  absl::MutexLock lock(&mu_);
  if (closed_ || busy_ >= capacity()) return false;
  ++busy_;
  tasks_.push_back(std::move(task));
  return true;
}

void WorkerPool::Close() {
  absl::MutexLock lock(&mu_);
  closed_ = true;
}

bool WorkerPool::WaitIdle(int timeout_ms) {
  absl::MutexLock lock(&mu_);
  return mu_.AwaitWithTimeout(absl::Condition(this, &WorkerPool::Idle),
                              absl::Milliseconds(timeout_ms));
}

int WorkerPool::busy() const {
  absl::MutexLock lock(&mu_);
  return busy_;
}

void WorkerPool::Run() {
  for (;;) {
    Task task;
    {
      absl::MutexLock lock(&mu_);
      mu_.Await(absl::Condition(this, &WorkerPool::HasWorkOrStopping));
      if (tasks_.empty()) return;  // stopping_ and nothing left
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    Slot slot(this);
    task(slot);
    task = nullptr;  // drop captures before the slot is freed
    slot.Release();
  }
}

}  // namespace lcplan::server
