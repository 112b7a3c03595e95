# libFuzzer targets (configure with clang++ and -DLCPLAN_BUILD_FUZZERS=ON; `make fuzz` does).
# Each target is built with -fsanitize=fuzzer,address,undefined and joins `lcplan-fuzzers`.
add_custom_target(lcplan-fuzzers)
function(lcplan_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(lcplan-fuzzers ${name})
endfunction()
add_subdirectory(map)
add_subdirectory(learn)
