#include "client/stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace lcplan::client {

double Percentile(const std::vector<double>& sorted, double p) {
  // The epsilon keeps 99.9 % of 1000 at rank 999 despite 0.999 * 1000 rounding up.
  const double rank = std::ceil(p / 100.0 * static_cast<double>(sorted.size()) - 1e-9);
  const size_t index = rank < 1.0 ? 0 : static_cast<size_t>(rank) - 1;
  return sorted[std::min(index, sorted.size() - 1)];
}

Summary Summarize(std::vector<double> values) {
  Summary s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.count = values.size();
  s.min = values.front();
  s.max = values.back();
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  s.p50 = Percentile(values, 50);
  s.p90 = Percentile(values, 90);
  s.p95 = Percentile(values, 95);
  s.p99 = Percentile(values, 99);
  s.p999 = Percentile(values, 99.9);
  return s;
}

}  // namespace lcplan::client
