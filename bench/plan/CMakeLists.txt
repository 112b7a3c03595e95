lcplan_executable(lcplan-plan-bench
  SOURCES plan_bench.cc
  DEPS lcplan_plan lcplan_bundle lcplan_learn lcplan_stats CLI11::CLI11 absl::strings absl::str_format)
