# GoogleTest suites, one folder per module; fuzz targets in tests/fuzz; the shared loopback-server
# fixture in tests/support (added from the top-level CMakeLists.txt: the benchmarks use it too).
add_subdirectory(dynamics)
add_subdirectory(proto)
add_subdirectory(image)
add_subdirectory(map)
add_subdirectory(scene)
add_subdirectory(mapfile)
add_subdirectory(medial)
add_subdirectory(bundle)
add_subdirectory(learn)
add_subdirectory(train)
add_subdirectory(plan)
add_subdirectory(stats)
add_subdirectory(sync)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(check)
add_subdirectory(tools)
add_subdirectory(deploy)
add_subdirectory(web)

# The suite itself: every registered test has a timeout.
add_test(NAME ctest_timeouts_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/meta/ctest_timeouts_test.py
                 ${CMAKE_CTEST_COMMAND} ${PROJECT_BINARY_DIR})
set_tests_properties(ctest_timeouts_test PROPERTIES TIMEOUT 120)
# A skip never hides a failure (cmake/SkipPolicy.cmake): a fixture project that fails and skips
# on purpose must turn its run red, and no test of this suite can be skipped unless declared in
# tests/allowed_skips.txt.
add_test(NAME skip_policy_fixture_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/meta/skip_policy_test.py fixture
                 ${CMAKE_COMMAND} ${CMAKE_CTEST_COMMAND} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(skip_policy_fixture_test PROPERTIES TIMEOUT 600)
add_test(NAME skip_policy_suite_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/meta/skip_policy_test.py suite
                 ${CMAKE_CTEST_COMMAND} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(skip_policy_suite_test PROPERTIES TIMEOUT 120)
# Every fuzz target replays its committed corpus (tests/fuzz/corpus/<target>).
add_test(NAME fuzz_corpus_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/meta/fuzz_corpus_test.py
                 ${CMAKE_CTEST_COMMAND} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz_corpus_test PROPERTIES TIMEOUT 120)
add_subdirectory(fuzz)
