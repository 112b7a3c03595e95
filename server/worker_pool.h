// A fixed pool of worker threads with admission control: TrySubmit admits a task only while
// fewer than capacity() tasks hold a slot, otherwise it refuses at once. A task holds its slot
// until it calls Slot::Release() (e.g. just before sending its reply, so that the client's next
// call is admitted) or returns. The queue never holds more than capacity() tasks, so an admitted
// task starts within microseconds and nothing ever waits unboundedly.
//
// Thread-safety: every method may be called from any thread. The destructor waits for running
// tasks to finish (callers make them finish, e.g. by cancelling), then joins the threads.
#ifndef LCPLAN_SERVER_WORKER_POOL_H_
#define LCPLAN_SERVER_WORKER_POOL_H_

#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"

namespace lcplan::server {

class WorkerPool {
 public:
  // A task's admission slot.
  class Slot {
   public:
    // Frees the slot now (idempotent); the task may still run to its end.
    void Release();

   private:
    friend class WorkerPool;
    explicit Slot(WorkerPool* pool) : pool_(pool) {}
    WorkerPool* pool_;
    bool released_ = false;
  };
  using Task = std::function<void(Slot&)>;

  // REQUIRES: threads >= 1.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Runs `task` on a worker if fewer than capacity() slots are taken; returns false (and drops
  // the task) otherwise or after Close().
  bool TrySubmit(Task task);

  // Refuses every later TrySubmit; running tasks continue.
  void Close();
  // Blocks until no slot is taken or `timeout_ms` passed; returns true if idle.
  bool WaitIdle(int timeout_ms);

  int capacity() const { return static_cast<int>(threads_.size()); }
  // Slots taken.
  int busy() const;

 private:
  void Run();
  void ReleaseSlot();
  // Await conditions.
  bool Idle() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return busy_ == 0; }
  bool HasWorkOrStopping() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return stopping_ || !tasks_.empty();
  }

  mutable absl::Mutex mu_;
  std::deque<Task> tasks_ ABSL_GUARDED_BY(mu_);  // at most capacity() long
  int busy_ ABSL_GUARDED_BY(mu_) = 0;            // slots taken
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;  // constant after construction
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_WORKER_POOL_H_
