# Fuzz targets. Each target's source defines LLVMFuzzerTestOneInput and is built two ways:
#  - with LCPLAN_BUILD_FUZZERS=ON (clang++; `make fuzz`): a libFuzzer program lcplan-fuzz-<name>
#    in build/fuzz/, instrumented with -fsanitize=fuzzer,address,undefined (the whole build gets
#    fuzzer-no-link coverage, see the top-level CMakeLists.txt); it joins `lcplan-fuzzers`, which
#    tests/fuzz/run.sh runs.
#  - otherwise (any compiler): a replay program lcplan-fuzz-<name>-replay in build/tests/ that runs
#    the target once on every file of its seed corpora, registered with ctest as
#    fuzz_replay_<name>. CORPUS lists the corpus directories (and globs of seed files).
add_custom_target(lcplan-fuzzers)
function(lcplan_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;CORPUS" ${ARGN})
  if(LCPLAN_BUILD_FUZZERS)
    set(exe lcplan-fuzz-${name})
    add_executable(${exe} ${ARG_SOURCES})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    add_dependencies(lcplan-fuzzers ${exe})
  else()
    set(exe lcplan-fuzz-${name}-replay)
    add_executable(${exe} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/tests/fuzz/replay_main.cc)
    set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
    add_test(NAME fuzz_replay_${name} COMMAND ${exe} ${ARG_CORPUS}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 120)
  endif()
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${ARG_DEPS})
  target_compile_definitions(${exe} PRIVATE LCPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            LCPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  lcplan_target_defaults(${exe})
endfunction()
set(LCPLAN_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
add_subdirectory(map)
add_subdirectory(mapfile)
add_subdirectory(learn)
add_subdirectory(server)
add_subdirectory(client)
