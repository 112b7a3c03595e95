# Clang's thread-safety analysis over every source that uses lcplan/sync/mutex.h (GUARDED_BY,
# REQUIRES, ...), when clang++-14 is installed (deploy/install-deps.sh --fuzz installs it; GCC
# ignores the annotations). Fails on an access to guarded state without its lock, and when the
# deliberately wrong thread_safety_negative.cc compiles cleanly (the check itself is broken).
find_program(LCPLAN_CLANGXX NAMES clang++-14)
if(LCPLAN_CLANGXX)
  add_test(NAME sync_thread_safety_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/thread_safety_check.py
                   ${PROJECT_BINARY_DIR} ${LCPLAN_CLANGXX})
  set_tests_properties(sync_thread_safety_test PROPERTIES TIMEOUT 600 LABELS sync)
endif()
