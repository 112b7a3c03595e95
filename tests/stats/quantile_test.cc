// The one quantile convention: linear interpolation between order statistics (numpy's default).
#include "lcplan/stats/quantile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lcplan::stats {
namespace {

TEST(QuantileTest, EvenSizedSamplesInterpolateBetweenTheMiddleValues) {
  // numpy.quantile([4, 1, 3, 2], q) for q = 0, 0.25, 0.5, 0.75, 0.9, 1.
  const std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(Median(v), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.9), 3.7);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Median({10, 20}), 15.0);
}

TEST(QuantileTest, OddSizedSamplesHitTheMiddleValue) {
  EXPECT_DOUBLE_EQ(Median({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(Quantile({5, 1, 3}, 0.25), 2.0);
  EXPECT_DOUBLE_EQ(Median({7}), 7.0);
  EXPECT_DOUBLE_EQ(Quantile({7}, 0.99), 7.0);
}

TEST(QuantileTest, LargeSampleAndEdges) {
  std::vector<double> v;
  for (int i = 1; i <= 1000; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(Median(v), 500.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.9), 900.1);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.999), 999.001);
  EXPECT_DOUBLE_EQ(QuantileOfSorted(v, -1.0), 1.0);  // clamped
  EXPECT_DOUBLE_EQ(QuantileOfSorted(v, 2.0), 1000.0);
  EXPECT_TRUE(std::isnan(Median({})));
}

}  // namespace
}  // namespace lcplan::stats
