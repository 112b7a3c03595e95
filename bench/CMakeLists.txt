# Google Benchmark programs (make bench) and bench programs that print JSON.
lcplan_benchmark(lcplan-bench-dynamics SOURCES dynamics_bench.cc DEPS lcplan_dynamics)
add_subdirectory(map)
add_subdirectory(learn)
add_subdirectory(plan)
add_subdirectory(server)
add_subdirectory(drive)
