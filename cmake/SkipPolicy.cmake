# Run by ctest, in place of the include file gtest_discover_tests writes for one lcplan_test
# program (cmake/LcplanHelpers.cmake, lcplan_apply_skip_policy), with these set:
#   lcplan_program         the program's name
#   lcplan_tests_file      the tests gtest_discover_tests discovered (its *_tests.cmake)
#   lcplan_allowed_skips   the allow-list file (LCPLAN_ALLOWED_SKIPS, tests/allowed_skips.txt)
#
# CMake's discovery gives every test SKIP_REGULAR_EXPRESSION "[  SKIPPED ]", which ctest checks
# before the exit code: a GTEST_SKIP() and also every test of a suite whose SetUpTestSuite failed
# (gtest prints them as SKIPPED and exits 1) show as "Skipped", and the run stays green. Here the
# tests are loaded with FAIL_REGULAR_EXPRESSION "[  SKIPPED ]" instead, so any skip FAILS its
# test, except for the tests the allow-list names, which get the skip expression back.
#
# Allow-list format: one test a line, its full gtest name (Suite.Test), whitespace, the reason it
# may skip (required); '#' starts a comment line.

if(NOT EXISTS "${lcplan_tests_file}")
  # As gtest_discover_tests' own include file does: a test that fails until the program is built.
  add_test("${lcplan_program}_NOT_BUILT" "${lcplan_program}_NOT_BUILT")
  return()
endif()

set(lcplan_skip_expr "[==[\\[  SKIPPED \\]]==]")
file(READ "${lcplan_tests_file}" lcplan_script)
string(FIND "${lcplan_script}" "add_test(" lcplan_has_tests)
string(FIND "${lcplan_script}" "SKIP_REGULAR_EXPRESSION ${lcplan_skip_expr}" lcplan_has_skip)
if(lcplan_has_tests GREATER -1 AND lcplan_has_skip EQUAL -1)
  message(FATAL_ERROR "${lcplan_tests_file}: no SKIP_REGULAR_EXPRESSION ${lcplan_skip_expr} to "
                      "replace (CMake's GoogleTest module changed): cmake/SkipPolicy.cmake "
                      "needs updating")
endif()
string(REPLACE "SKIP_REGULAR_EXPRESSION ${lcplan_skip_expr}"
               "FAIL_REGULAR_EXPRESSION ${lcplan_skip_expr}" lcplan_script "${lcplan_script}")
cmake_language(EVAL CODE "${lcplan_script}")

# The declared skips among this program's tests (${lcplan_program}_TESTS, set by the script).
if(EXISTS "${lcplan_allowed_skips}")
  file(STRINGS "${lcplan_allowed_skips}" lcplan_allow_lines REGEX "^[^#]")
  foreach(lcplan_line IN LISTS lcplan_allow_lines)
    if(NOT lcplan_line MATCHES "^([^ \t]+)[ \t]+[^ \t]")
      message(FATAL_ERROR "${lcplan_allowed_skips}: '${lcplan_line}' is not 'Suite.Test reason'")
    endif()
    # (list(FIND): ctest reads this file without policies, so if(IN_LIST) is not there.)
    list(FIND ${lcplan_program}_TESTS "${CMAKE_MATCH_1}" lcplan_index)
    if(lcplan_index GREATER -1)
      set_tests_properties("${CMAKE_MATCH_1}" PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
    endif()
  endforeach()
endif()
