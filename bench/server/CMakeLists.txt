# The service benchmarks (issue 6): one program printing one JSON line.
if(TARGET lcplan_server_in_process AND TARGET lcplan_client)
  lcplan_executable(lcplan-bench-server SOURCES server_bench.cc
                    DEPS lcplan_server_in_process lcplan_client CLI11::CLI11)
endif()
