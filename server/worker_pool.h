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

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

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

  mutable std::mutex mu_;
  std::condition_variable work_cv_;   // tasks_ non-empty or stopping_
  std::condition_variable idle_cv_;   // busy_ dropped
  std::deque<Task> tasks_;            // guarded by mu_; at most capacity() long
  int busy_ = 0;                      // guarded by mu_: slots taken
  bool closed_ = false;               // guarded by mu_
  bool stopping_ = false;             // guarded by mu_
  std::vector<std::thread> threads_;  // constant after construction
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_WORKER_POOL_H_
