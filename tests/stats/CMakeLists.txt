lcplan_test(quantile_test SOURCES quantile_test.cc DEPS lcplan_stats)
