lcplan_executable(lcplan-plan-bench
  SOURCES plan_bench.cc
  DEPS lcplan_plan lcplan_bundle lcplan_learn lcplan_stats lcplan_jsonl lcplan_ompl_log CLI11::CLI11
       absl::status absl::statusor absl::strings)

lcplan_executable(lcplan-bench-edges
  SOURCES edge_quality.cc
  DEPS lcplan_plan lcplan_bundle lcplan_learn lcplan_stats lcplan_jsonl CLI11::CLI11 absl::strings
       absl::str_format)
# It measures the plan module's expansion functions themselves (private, like the tests do).
target_include_directories(lcplan-bench-edges PRIVATE ${PROJECT_SOURCE_DIR})

lcplan_executable(lcplan-bench-obstacles
  SOURCES obstacles_bench.cc
  DEPS lcplan_plan lcplan_bundle lcplan_learn lcplan_scene lcplan_stats lcplan_jsonl CLI11::CLI11
       absl::strings)
target_include_directories(lcplan-bench-obstacles PRIVATE ${PROJECT_SOURCE_DIR})
