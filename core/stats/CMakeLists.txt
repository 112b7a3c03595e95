# Order statistics with one convention for every report (client, train, bench).
lcplan_library(lcplan_stats SOURCES quantile.cc)
