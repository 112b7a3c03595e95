# The service benchmarks: one program printing one JSON line.
lcplan_executable(lcplan-bench-server SOURCES server_bench.cc
                  DEPS lcplan_loopback_server lcplan_client lcplan_stats CLI11::CLI11)
lcplan_executable(lcplan-bench-deadline SOURCES deadline_bench.cc
                  DEPS lcplan_loopback_server lcplan_client lcplan_stats CLI11::CLI11)
lcplan_executable(lcplan-bench-soak SOURCES soak_bench.cc
                  DEPS lcplan_loopback_server lcplan_client CLI11::CLI11)
