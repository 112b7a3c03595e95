// Quantiles of a sample (latencies, costs, errors), with one convention for the whole tree:
// linear interpolation between order statistics, numpy's default (Hyndman & Fan type 7). For the
// sorted sample x[0] <= ... <= x[n-1] and q in [0, 1], with h = (n - 1) q,
//   Q(q) = x[floor(h)] + (h - floor(h)) (x[floor(h) + 1] - x[floor(h)]),
// so Q(0) is the minimum, Q(1) the maximum and the median of an even-sized sample the mean of its
// two middle values.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_STATS_QUANTILE_H_
#define LCPLAN_STATS_QUANTILE_H_

#include <span>
#include <vector>

namespace lcplan::stats {

// Q(q) of an already sorted sample. REQUIRES: `sorted` non-empty and ascending; q in [0, 1]
// (clamped otherwise).
double QuantileOfSorted(std::span<const double> sorted, double q);

// Q(q) of `values` in any order; NaN for an empty sample.
double Quantile(std::vector<double> values, double q);

// Quantile(values, 0.5).
double Median(std::vector<double> values);

}  // namespace lcplan::stats

#endif  // LCPLAN_STATS_QUANTILE_H_
