#include "client/stats.h"

#include <algorithm>
#include <numeric>

#include "lcplan/stats/quantile.h"

namespace lcplan::client {

Summary Summarize(std::vector<double> values) {
  Summary s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.count = values.size();
  s.min = values.front();
  s.max = values.back();
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  s.p50 = stats::QuantileOfSorted(values, 0.50);
  s.p90 = stats::QuantileOfSorted(values, 0.90);
  s.p95 = stats::QuantileOfSorted(values, 0.95);
  s.p99 = stats::QuantileOfSorted(values, 0.99);
  s.p999 = stats::QuantileOfSorted(values, 0.999);
  return s;
}

}  // namespace lcplan::client
