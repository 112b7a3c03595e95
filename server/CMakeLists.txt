# lcplan-server: the gRPC planning service.
#   lcplan_server_base  worker pool, admission, metrics, status mapping, budgets (no core deps)
#   lcplan_server       the service and server as a library (the program, tests and benchmarks)
#   lcplan-server       the program
add_library(lcplan_server_base STATIC budget.cc metrics.cc status.cc worker_pool.cc)
target_include_directories(lcplan_server_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lcplan_server_base PUBLIC
  lcplan_sync gRPC::grpc++ prometheus-cpp::core absl::status absl::time Threads::Threads)
lcplan_target_defaults(lcplan_server_base)

add_library(lcplan_server STATIC catalog.cc convert.cc names.cc plan_limits.cc reloader.cc server.cc service.cc)
target_link_libraries(lcplan_server PUBLIC
  lcplan_server_base lcplan_grpc lcplan_plan lcplan_bundle lcplan_map lcplan_learn
  gRPC::grpc++ gRPC::grpc++_reflection prometheus-cpp::pull spdlog::spdlog
  absl::status absl::statusor absl::strings absl::str_format)
lcplan_target_defaults(lcplan_server)
lcplan_executable(lcplan-server SOURCES main.cc DEPS lcplan_server CLI11::CLI11)
