# Helpers shared by every CMakeLists.txt of lcplan.

# The skip policy of lcplan_test's programs: ctest-time script, and the allow-list it reads (a
# test program's skips fail unless declared there; cmake/SkipPolicy.cmake says how).
set(LCPLAN_SKIP_POLICY "${CMAKE_CURRENT_LIST_DIR}/SkipPolicy.cmake")
set(LCPLAN_ALLOWED_SKIPS "${CMAKE_CURRENT_LIST_DIR}/../tests/allowed_skips.txt"
    CACHE FILEPATH "tests that may be reported Skipped (one 'Suite.Test reason' a line)")

# Project-code compile settings: C++20, -Wall -Wextra, warnings as errors (project targets only).
function(lcplan_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# lcplan_library(NAME SOURCES a.cc b.cc DEPS lib1 lib2)
# A static library of core code: its public headers are under core/include/lcplan/<module>/, its
# private ones next to its sources, included by their path from the repository root
# ("core/plan/dirt.h").
function(lcplan_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/core/include
                                     PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  lcplan_target_defaults(${name})
endfunction()

# lcplan_executable(NAME SOURCES ... DEPS ...): a program that lands in build/bin/.
function(lcplan_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  lcplan_target_defaults(${name})
endfunction()

# lcplan_test(NAME SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s] [SERIAL]): one GoogleTest
# executable, registered with ctest test by test (gtest_discover_tests), run from the source tree
# so tests can read data/maps and models/. Tests may include private headers and test support by
# their path from the repository root ("core/plan/dirt.h", "tests/support/loopback_server.h").
# TIMEOUT: seconds each test may run (default 300). SERIAL: its tests never run alongside other
# tests (ctest RUN_SERIAL), for tests that measure budgets and latencies against the wall clock.
function(lcplan_test name)
  cmake_parse_arguments(ARG "SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set(props TIMEOUT ${ARG_TIMEOUT})
  if(ARG_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  # Every test is labelled with its suite, the program name's first word (server_e2e_test ->
  # "server"), so that `ctest -L '^(server|plan|learn)$'` selects whole suites.
  string(REGEX REPLACE "_.*" "" suite "${name}")
  list(APPEND ARG_LABELS ${suite})
  list(APPEND props LABELS "${ARG_LABELS}")
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE LCPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             LCPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  lcplan_target_defaults(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES ${props}
                       DISCOVERY_TIMEOUT 60)
  lcplan_apply_skip_policy(${name})
endfunction()

# Replaces the ctest include file that gtest_discover_tests just added for `name` by one that
# loads the same discovered tests through cmake/SkipPolicy.cmake: there a "[  SKIPPED ]" in a
# test's output (GTEST_SKIP, or a failed SetUpTestSuite, which CMake's discovery reports as
# Skipped) fails the test unless LCPLAN_ALLOWED_SKIPS declares it.
function(lcplan_apply_skip_policy name)
  get_property(includes DIRECTORY PROPERTY TEST_INCLUDE_FILES)
  list(POP_BACK includes gtest_include)
  if(NOT gtest_include MATCHES "/${name}\\[[0-9]+\\]_include\\.cmake$")
    message(FATAL_ERROR "lcplan_test(${name}): gtest_discover_tests added '${gtest_include}', "
                        "not its include file: cmake/LcplanHelpers.cmake needs updating")
  endif()
  string(REGEX REPLACE "_include\\.cmake$" "_tests.cmake" gtest_tests "${gtest_include}")
  set(policy "${CMAKE_CURRENT_BINARY_DIR}/${name}_skip_policy.cmake")
  file(WRITE "${policy}"
       "set(lcplan_program [==[${name}]==])\n"
       "set(lcplan_tests_file [==[${gtest_tests}]==])\n"
       "set(lcplan_allowed_skips [==[${LCPLAN_ALLOWED_SKIPS}]==])\n"
       "include([==[${LCPLAN_SKIP_POLICY}]==])\n")
  list(APPEND includes "${policy}")
  set_property(DIRECTORY PROPERTY TEST_INCLUDE_FILES "${includes}")
endfunction()

# lcplan_benchmark(NAME SOURCES ... DEPS ...): a Google Benchmark program in build/bin/.
function(lcplan_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_compile_definitions(${name} PRIVATE LCPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  lcplan_target_defaults(${name})
endfunction()
