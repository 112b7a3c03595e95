// Order statistics of a sample (latencies, costs, iterations), as load testers report them.
#ifndef LCPLAN_CLIENT_STATS_H_
#define LCPLAN_CLIENT_STATS_H_

#include <cstddef>
#include <vector>

namespace lcplan::client {

struct Summary {
  std::size_t count = 0;
  double min = 0.0;
  double mean = 0.0;
  double p50 = 0.0;
  double p90 = 0.0;
  double p95 = 0.0;
  double p99 = 0.0;
  double p999 = 0.0;
  double max = 0.0;
};

// Percentiles pNN = stats::QuantileOfSorted(sample, NN / 100) (linear interpolation between order
// statistics, see lcplan/stats/quantile.h). An empty sample gives all zeros.
Summary Summarize(std::vector<double> values);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_STATS_H_
