# Mutex, MutexLock and CondVar over std::mutex with Clang's thread-safety annotations (header only;
# no other module). The check that compiles their users with -Wthread-safety: tests/sync/.
add_library(lcplan_sync INTERFACE)
target_include_directories(lcplan_sync INTERFACE ${PROJECT_SOURCE_DIR}/core/include)
target_link_libraries(lcplan_sync INTERFACE absl::base Threads::Threads)
