// A fixed pool of worker threads with admission control. A task holds one of capacity() slots
// from admission until it calls Slot::Release() (e.g. just before sending its reply, so that the
// client's next call is admitted) or returns; there are as many threads as slots, so an admitted
// task starts within microseconds.
//
// When every slot is taken, Submit may let a task wait for one, for at most its
// Admission::max_wait, in a queue of at most capacity() waiting tasks: a slot that frees goes to
// the oldest waiting task that is not cancelled. A task whose wait ends without a slot (its
// max_wait passed, its `cancelled` became true, or the pool was closed) is dropped and its
// `refused` is called, on the pool's admission thread. So nothing waits unboundedly, and beyond
// capacity() running plus capacity() waiting tasks every submission is refused at once.
//
// Thread-safety: every method may be called from any thread; mu_ guards the pool's state
// (GUARDED_BY below) and changed_ is signalled after every change of it. The destructor refuses
// waiting tasks, waits for running tasks to finish (callers make them finish, e.g. by cancelling),
// then joins the threads.
#ifndef LCPLAN_SERVER_WORKER_POOL_H_
#define LCPLAN_SERVER_WORKER_POOL_H_

#include <deque>
#include <functional>
#include <optional>
#include <thread>
#include <vector>

#include "absl/time/time.h"
#include "lcplan/sync/mutex.h"

namespace lcplan::server {

class WorkerPool {
 public:
  // A task's admission slot.
  class Slot {
   public:
    // Frees the slot now (idempotent); the task may still run to its end.
    void Release();
    // How long the task waited for its slot; nullopt when one was free at once.
    std::optional<absl::Duration> waited() const { return waited_; }

   private:
    friend class WorkerPool;
    Slot(WorkerPool* pool, std::optional<absl::Duration> waited) : pool_(pool), waited_(waited) {}
    WorkerPool* pool_;
    std::optional<absl::Duration> waited_;
    bool released_ = false;
  };
  using Task = std::function<void(Slot&)>;

  // Why a task that waited for a slot was dropped.
  enum class Refusal { kTimedOut, kCancelled, kClosed };
  // How a task may wait when every slot is taken.
  struct Admission {
    // Longest wait for a slot; zero (or less) refuses at once.
    absl::Duration max_wait = absl::ZeroDuration();
    // Polled while the task waits, at least every kCancelPoll; true drops the task (kCancelled).
    // May be empty. Must be cheap and must not call into the pool.
    std::function<bool()> cancelled;
    // Called exactly once, on the admission thread and outside the pool's lock, for a task that
    // waited and will not run. Required when max_wait > 0; must not block.
    std::function<void(Refusal)> refused;
  };
  // What Submit did with a task.
  enum class Submitted { kRunning, kWaiting, kRefused };
  // How often `Admission::cancelled` of a waiting task is polled.
  static constexpr absl::Duration kCancelPoll = absl::Milliseconds(2);

  // REQUIRES: threads >= 1.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // kRunning: a slot was free, `task` runs on a worker. kWaiting: every slot is taken and `task`
  // waits (see the top of this file); later either it runs or admission.refused is called.
  // kRefused (the task is dropped, nothing is called): every slot is taken and the task may not
  // wait (max_wait <= 0) or capacity() tasks are waiting already, or the pool is closed.
  Submitted Submit(Task task, Admission admission);
  // Submit without waiting: true if `task` runs.
  bool TrySubmit(Task task) { return Submit(std::move(task), {}) == Submitted::kRunning; }

  // Refuses every later submission and every waiting task (kClosed); running tasks continue.
  void Close();
  // Blocks until no slot is taken and no task waits, or `timeout_ms` passed; returns true if idle.
  bool WaitIdle(int timeout_ms);

  int capacity() const { return static_cast<int>(threads_.size()); }
  // Slots taken.
  int busy() const;
  // Tasks waiting for a slot.
  int waiting() const;

 private:
  struct Waiter {
    Task task;
    Admission admission;
    absl::Time since;
    absl::Time until;
  };
  struct Queued {
    Task task;
    std::optional<absl::Duration> waited;
  };
  struct Dropped {
    std::function<void(Refusal)> refused;
    Refusal why;
  };

  void Run() EXCLUDES(mu_);
  void Admit() EXCLUDES(mu_);  // the admission thread: drops waiters whose wait is over
  void ReleaseSlot() EXCLUDES(mu_);
  // Queues `task` for a worker, with the wait it had.
  void StartLocked(Task task, std::optional<absl::Duration> waited) REQUIRES(mu_);
  // Removes the waiters whose wait is over at `now` (every one when closed).
  std::vector<Dropped> TakeDroppedLocked(absl::Time now) REQUIRES(mu_);
  absl::Time NextAdmissionCheckLocked(absl::Time now) const REQUIRES(mu_);
  // Wait predicates (changed_).
  bool Idle() const REQUIRES(mu_) { return busy_ == 0 && waiting_.empty(); }
  bool HasWorkOrStopping() const REQUIRES(mu_) { return stopping_ || !tasks_.empty(); }
  bool HasWaitersOrStopping() const REQUIRES(mu_) { return stopping_ || !waiting_.empty(); }
  bool ClosedWithWaiters() const REQUIRES(mu_) {
    return stopping_ || (closed_ && !waiting_.empty());
  }

  // Every function that changes the state mu_ guards signals changed_ (all waiters) before it
  // unlocks.
  mutable sync::Mutex mu_;
  sync::CondVar changed_{&mu_};
  std::deque<Queued> tasks_ GUARDED_BY(mu_);    // admitted, not started; <= capacity()
  std::deque<Waiter> waiting_ GUARDED_BY(mu_);  // oldest first; <= capacity()
  int busy_ GUARDED_BY(mu_) = 0;                // slots taken
  bool closed_ GUARDED_BY(mu_) = false;
  bool stopping_ GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;  // constant after construction
  std::thread admission_thread_;
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_WORKER_POOL_H_
