# Google Benchmark programs (make bench) and bench programs that print JSON.
lcplan_benchmark(lcplan-bench-dynamics SOURCES dynamics_bench.cc DEPS lcplan_dynamics)
lcplan_optional_subdirectory(map)
lcplan_optional_subdirectory(learn)
lcplan_optional_subdirectory(plan)
lcplan_optional_subdirectory(server)
