lcplan_executable(lcplan-plan-bench
  SOURCES plan_bench.cc
  DEPS lcplan_plan lcplan_bundle lcplan_learn lcplan_stats CLI11::CLI11 absl::strings absl::str_format
       nlohmann_json::nlohmann_json)

lcplan_executable(lcplan-bench-edges
  SOURCES edge_quality.cc
  DEPS lcplan_plan lcplan_bundle lcplan_learn lcplan_stats CLI11::CLI11 absl::strings absl::str_format
       nlohmann_json::nlohmann_json)
# It measures the plan module's expansion functions themselves (private, like the tests do).
target_include_directories(lcplan-bench-edges PRIVATE ${PROJECT_SOURCE_DIR})

lcplan_executable(lcplan-bench-obstacles
  SOURCES obstacles_bench.cc
  DEPS lcplan_plan lcplan_bundle lcplan_learn lcplan_scene lcplan_stats CLI11::CLI11 absl::strings
       nlohmann_json::nlohmann_json)
