// A minimal fork-join helper for core/train (private header).
#ifndef LCPLAN_CORE_TRAIN_PARALLEL_H_
#define LCPLAN_CORE_TRAIN_PARALLEL_H_

#include <algorithm>
#include <atomic>
#include <functional>
#include <thread>
#include <vector>

namespace lcplan::train {

// Runs fn(i) for i in [0, n) on up to `threads` threads (the caller's included), each index
// exactly once, in no particular order. Returns when all are done. fn must not throw.
inline void ParallelFor(int n, int threads, const std::function<void(int)>& fn) {
  const int workers = std::max(1, std::min(threads, n));
  if (workers <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<int> next{0};
  auto loop = [&] {
    for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) fn(i);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (int w = 1; w < workers; ++w) pool.emplace_back(loop);
  loop();
  for (std::thread& t : pool) t.join();
}

// Resolves a thread-count option: <= 0 means all hardware threads.
inline int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace lcplan::train

#endif  // LCPLAN_CORE_TRAIN_PARALLEL_H_
