# A project of tests that fail or skip ON PURPOSE, registered with lcplan's own lcplan_test (from
# LCPLAN_SOURCE_DIR/cmake), for tests/meta/skip_policy_test.py, which configures, builds and runs
# it in its own build directory. It is not part of lcplan's build or of its ctest run.
cmake_minimum_required(VERSION 3.22)
project(lcplan_skip_fixture CXX)
if(NOT LCPLAN_SOURCE_DIR)
  message(FATAL_ERROR "configure with -DLCPLAN_SOURCE_DIR=<lcplan's source tree>")
endif()
list(APPEND CMAKE_MODULE_PATH "${LCPLAN_SOURCE_DIR}/cmake")
set(LCPLAN_ALLOWED_SKIPS "${CMAKE_CURRENT_SOURCE_DIR}/allowed_skips.txt" CACHE FILEPATH "")
include(LcplanHelpers)
enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)
lcplan_test(fixture_test SOURCES fixture_test.cc TIMEOUT 60)
