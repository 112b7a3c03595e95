cmake_minimum_required(VERSION 3.22)
project(lcplan VERSION 0.1.0 LANGUAGES CXX C)

option(LCPLAN_BUILD_TESTS "Build the GoogleTest suites (run with ctest)" ON)
option(LCPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(LCPLAN_BUILD_FUZZERS "Build libFuzzer targets (needs CMAKE_CXX_COMPILER=clang++)" OFF)
set(LCPLAN_SANITIZE "" CACHE STRING "Sanitizer for the whole build: '', 'address' or 'thread'")
set_property(CACHE LCPLAN_SANITIZE PROPERTY STRINGS "" address thread)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# address: ASan + UBSan, and any undefined behaviour stops the program (no recovery), so a test
# fails on it. Run the tests with the suppressions of tests/sanitizers (make test-sanitize does).
if(LCPLAN_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
elseif(LCPLAN_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT LCPLAN_SANITIZE STREQUAL "")
  message(FATAL_ERROR "LCPLAN_SANITIZE must be '', 'address' or 'thread', not '${LCPLAN_SANITIZE}'")
endif()

# Fuzzers: every target gets libFuzzer's coverage instrumentation (the fuzz entry points link
# -fsanitize=fuzzer, tests/fuzz/CMakeLists.txt); combine with LCPLAN_SANITIZE=address.
if(LCPLAN_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(LcplanHelpers)

find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
# cairo (Debian libcairo2-dev): core/image draws its pictures with it; PNG and SVG output.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(ZLIB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)

# OMPL 1.5.2's config exports variables, not targets: wrap them once.
add_library(lcplan_ompl INTERFACE)
target_include_directories(lcplan_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(lcplan_ompl INTERFACE ${OMPL_LIBRARIES} Boost::serialization
                                            Boost::filesystem Boost::system)

if(LCPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(LCPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(proto)
add_subdirectory(core)
add_subdirectory(tools)
add_subdirectory(server)
add_subdirectory(client)
if(LCPLAN_BUILD_TESTS OR LCPLAN_BUILD_BENCHMARKS)
  # The loopback-server fixture that the tests and the service benchmark share.
  add_subdirectory(tests/support)
endif()
if(LCPLAN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LCPLAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
