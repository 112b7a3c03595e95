# The offline tools' (and the planner benchmark's) --json output, through the real binaries.
lcplan_test(tools_json_test SOURCES tools_json_test.cc DEPS nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(tools_json_test lcplan-prep lcplan-train)
if(LCPLAN_BUILD_BENCHMARKS)
  lcplan_test(plan_bench_json_test SOURCES plan_bench_json_test.cc
              DEPS nlohmann_json::nlohmann_json TIMEOUT 120)
  add_dependencies(plan_bench_json_test lcplan-prep lcplan-plan-bench)
endif()
