# The request path: two in-process servers (request_path.h) need the shipped models and the
# bundled Berlin_0_256 map (make build writes build/maps).
add_library(lcplan_fuzz_request_path STATIC request_path.cc)
target_include_directories(lcplan_fuzz_request_path PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lcplan_fuzz_request_path PUBLIC lcplan_loopback_server)
target_compile_definitions(lcplan_fuzz_request_path PRIVATE LCPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                            LCPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
lcplan_target_defaults(lcplan_fuzz_request_path)
lcplan_fuzzer(request-path SOURCES request_path_fuzzer.cc DEPS lcplan_fuzz_request_path
              CORPUS ${LCPLAN_FUZZ_CORPUS}/request-path)
if(NOT LCPLAN_BUILD_FUZZERS)
  # Writes the committed seed corpus (see its header for the command).
  add_executable(fuzz-write-request-seeds write_request_seeds.cc)
  target_link_libraries(fuzz-write-request-seeds PRIVATE lcplan_fuzz_request_path)
  set_target_properties(fuzz-write-request-seeds PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_compile_definitions(fuzz-write-request-seeds PRIVATE
                             LCPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             LCPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  lcplan_target_defaults(fuzz-write-request-seeds)
endif()
