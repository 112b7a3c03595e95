#include "server/worker_pool.h"

#include <chrono>
#include <utility>

namespace lcplan::server {

WorkerPool::WorkerPool(int threads) {
  threads_.reserve(threads);
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { Run(); });
}

WorkerPool::~WorkerPool() {
  {
    std::unique_lock lock(mu_);
    closed_ = true;
    idle_cv_.wait(lock, [this] { return busy_ == 0; });
    stopping_ = true;
  }
  work_cv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::Slot::Release() {
  if (released_) return;
  released_ = true;
  pool_->ReleaseSlot();
}

void WorkerPool::ReleaseSlot() {
  {
    std::lock_guard lock(mu_);
    --busy_;
  }
  idle_cv_.notify_all();
}

bool WorkerPool::TrySubmit(Task task) {
  {
    std::lock_guard lock(mu_);
    if (closed_ || busy_ >= capacity()) return false;
    ++busy_;
    tasks_.push_back(std::move(task));
  }
  work_cv_.notify_one();
  return true;
}

void WorkerPool::Close() {
  std::lock_guard lock(mu_);
  closed_ = true;
}

bool WorkerPool::WaitIdle(int timeout_ms) {
  std::unique_lock lock(mu_);
  return idle_cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                           [this] { return busy_ == 0; });
}

int WorkerPool::busy() const {
  std::lock_guard lock(mu_);
  return busy_;
}

void WorkerPool::Run() {
  for (;;) {
    Task task;
    {
      std::unique_lock lock(mu_);
      work_cv_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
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
