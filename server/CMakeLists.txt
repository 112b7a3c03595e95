# lcplan-server: the gRPC planning service.
#   lcplan_server_base  worker pool, admission, metrics, status mapping, budgets (no core deps)
#   lcplan_server       the service and server as a library (tests and benchmarks start it
#                       in-process on 127.0.0.1:0)
#   lcplan-server       the program
add_library(lcplan_server_base STATIC budget.cc metrics.cc status.cc worker_pool.cc)
target_include_directories(lcplan_server_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lcplan_server_base PUBLIC
  gRPC::grpc++ prometheus-cpp::core absl::status Threads::Threads)
lcplan_target_defaults(lcplan_server_base)

# The service needs the planning core (plan, map bundle, learn); until those modules exist only the
# base library is built.
if(TARGET lcplan_plan AND TARGET lcplan_bundle AND TARGET lcplan_learn)
  add_library(lcplan_server STATIC catalog.cc convert.cc server.cc service.cc)
  target_link_libraries(lcplan_server PUBLIC
    lcplan_server_base lcplan_grpc lcplan_plan lcplan_bundle lcplan_map lcplan_learn
    gRPC::grpc++ gRPC::grpc++_reflection prometheus-cpp::pull spdlog::spdlog
    absl::status absl::statusor absl::strings absl::str_format)
  lcplan_target_defaults(lcplan_server)
  lcplan_executable(lcplan-server SOURCES main.cc DEPS lcplan_server CLI11::CLI11)

  # An in-process server on 127.0.0.1:0 with one model and one map, for tests and benchmarks.
  add_library(lcplan_server_in_process STATIC in_process_server.cc)
  target_link_libraries(lcplan_server_in_process PUBLIC lcplan_server lcplan_plan)
  lcplan_target_defaults(lcplan_server_in_process)
else()
  message(STATUS "server: lcplan_plan/lcplan_bundle/lcplan_learn missing; building lcplan_server_base only")
endif()
