// A temporary directory for a test, removed (recursively) on destruction. Header-only: any test
// target may include it.
#ifndef LCPLAN_TESTS_SUPPORT_TEMP_DIR_H_
#define LCPLAN_TESTS_SUPPORT_TEMP_DIR_H_

#include <filesystem>
#include <random>
#include <system_error>

#include "absl/strings/str_format.h"

namespace lcplan::testing {

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    do {
      path_ = std::filesystem::temp_directory_path() / absl::StrFormat("lcplan-test-%08x", rd());
    } while (!std::filesystem::create_directory(path_));
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_TEMP_DIR_H_
