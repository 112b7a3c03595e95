# Order statistics with one convention for every report (client, train, bench), and the one
# format of durations for people.
lcplan_library(lcplan_stats SOURCES quantile.cc duration.cc)
