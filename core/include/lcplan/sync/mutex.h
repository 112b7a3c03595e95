// A mutex whose locking Clang checks at compile time (-Wthread-safety), over std::mutex so that
// ThreadSanitizer still sees every lock: Mutex, MutexLock (a scoped lock) and CondVar (a condition
// variable on a Mutex), as leveldb's port::Mutex, MutexLock and port::CondVar.
//
// State a mutex guards is declared `GUARDED_BY(mu_)`; functions that expect the lock held are
// `REQUIRES(mu_)`, functions that take or drop it `ACQUIRE(mu_)` / `RELEASE(mu_)`. The macros
// expand to Clang's thread-safety attributes under Clang and to nothing elsewhere (GCC), so they
// cost nothing at run time. `make thread-safety` (tests/sync/thread_safety_check.py) compiles the
// sources that include this header with clang++ -Wthread-safety -Werror=thread-safety.
//
// Thread-safety: Mutex and CondVar are for use from any thread; a MutexLock belongs to the thread
// that made it.
#ifndef LCPLAN_SYNC_MUTEX_H_
#define LCPLAN_SYNC_MUTEX_H_

#include <chrono>
#include <condition_variable>
#include <mutex>

// Abseil (which gRPC includes) defines GUARDED_BY, PT_GUARDED_BY and NO_THREAD_SAFETY_ANALYSIS
// unconditionally: take its definitions first, so that the names below mean one thing in every
// translation unit, and define only the missing ones.
#include "absl/base/thread_annotations.h"

#if defined(__clang__)
#define LCPLAN_THREAD_ANNOTATION_(x) __attribute__((x))
#else
#define LCPLAN_THREAD_ANNOTATION_(x)
#endif

#ifndef CAPABILITY
#define CAPABILITY(x) LCPLAN_THREAD_ANNOTATION_(capability(x))
#endif
#ifndef SCOPED_CAPABILITY
#define SCOPED_CAPABILITY LCPLAN_THREAD_ANNOTATION_(scoped_lockable)
#endif
#ifndef GUARDED_BY
#define GUARDED_BY(x) LCPLAN_THREAD_ANNOTATION_(guarded_by(x))
#endif
#ifndef PT_GUARDED_BY
#define PT_GUARDED_BY(x) LCPLAN_THREAD_ANNOTATION_(pt_guarded_by(x))
#endif
#ifndef REQUIRES
#define REQUIRES(...) LCPLAN_THREAD_ANNOTATION_(requires_capability(__VA_ARGS__))
#endif
#ifndef ACQUIRE
#define ACQUIRE(...) LCPLAN_THREAD_ANNOTATION_(acquire_capability(__VA_ARGS__))
#endif
#ifndef RELEASE
#define RELEASE(...) LCPLAN_THREAD_ANNOTATION_(release_capability(__VA_ARGS__))
#endif
#ifndef EXCLUDES
#define EXCLUDES(...) LCPLAN_THREAD_ANNOTATION_(locks_excluded(__VA_ARGS__))
#endif
#ifndef NO_THREAD_SAFETY_ANALYSIS
#define NO_THREAD_SAFETY_ANALYSIS LCPLAN_THREAD_ANNOTATION_(no_thread_safety_analysis)
#endif

namespace lcplan::sync {

class CondVar;

// std::mutex as a capability. Not recursive.
class CAPABILITY("mutex") Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;

  void Lock() ACQUIRE() { mu_.lock(); }
  // REQUIRES: held by the calling thread.
  void Unlock() RELEASE() { mu_.unlock(); }

 private:
  friend class CondVar;
  std::mutex mu_;
};

// Holds `mu` from construction to destruction.
class SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex* mu) ACQUIRE(mu) : mu_(mu) { mu_->Lock(); }
  ~MutexLock() RELEASE() { mu_->Unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex* const mu_;
};

// A condition variable on one Mutex (std::condition_variable). Every Wait requires that mutex held
// and returns with it held again; wake-ups may be spurious, so callers wait in a loop on their
// condition: `while (!Ready()) cv_.Wait();`.
class CondVar {
 public:
  // `mu` must outlive the CondVar.
  explicit CondVar(Mutex* mu) : mu_(mu) {}
  CondVar(const CondVar&) = delete;
  CondVar& operator=(const CondVar&) = delete;

  // Releases the mutex until woken, then takes it again.
  void Wait() {
    std::unique_lock<std::mutex> lock(mu_->mu_, std::adopt_lock);
    cv_.wait(lock);
    lock.release();  // the caller still holds the mutex
  }
  // Wait, until woken or `deadline` (any clock) passed; false when it returned because the
  // deadline passed.
  template <typename Clock, typename Duration>
  bool WaitUntil(const std::chrono::time_point<Clock, Duration>& deadline) {
    std::unique_lock<std::mutex> lock(mu_->mu_, std::adopt_lock);
    const std::cv_status woken = cv_.wait_until(lock, deadline);
    lock.release();
    return woken == std::cv_status::no_timeout;
  }
  void Signal() { cv_.notify_one(); }
  void SignalAll() { cv_.notify_all(); }

 private:
  Mutex* const mu_;
  std::condition_variable cv_;
};

}  // namespace lcplan::sync

#endif  // LCPLAN_SYNC_MUTEX_H_
