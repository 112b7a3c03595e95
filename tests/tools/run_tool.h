// Running the offline programs (build/bin/) in tests, and reading their --json lines.
#ifndef LCPLAN_TESTS_TOOLS_RUN_TOOL_H_
#define LCPLAN_TESTS_TOOLS_RUN_TOOL_H_

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"

namespace lcplan::tools_test {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Quotes, a backslash and control characters: all legal in a Linux file name.
inline const std::string kAwkward = "a \"q\" \\ b\t\x01\x1f\n c";

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "lcplan-tools-json-XXXXXX").string();
    if (mkdtemp(tmpl.data()) != nullptr) path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs build/bin/`program` with `args` as they are (no shell: no quoting), stdout and stderr
// captured.
inline RunResult RunTool(const fs::path& dir, const std::string& program,
                         std::vector<std::string> args) {
  const std::string binary = std::string(LCPLAN_BINARY_DIR) + "/bin/" + program;
  const fs::path out_path = dir / "stdout";
  const fs::path err_path = dir / "stderr";
  args.insert(args.begin(), binary);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  RunResult r;
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0) _exit(127);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err < 0 || dup2(err, STDERR_FILENO) < 0) _exit(127);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid) return r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(out_path);
  r.err = ReadFile(err_path);
  return r;
}

// The output's JSON lines, parsed (fails the test on a line that is not JSON).
inline std::vector<Json> JsonLines(const std::string& out) {
  std::vector<Json> lines;
  std::stringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    EXPECT_FALSE(j.is_discarded()) << line;
    lines.push_back(j);
  }
  return lines;
}

inline std::vector<std::string> Keys(const Json& object) {
  std::vector<std::string> keys;
  for (auto it = object.begin(); it != object.end(); ++it) keys.push_back(it.key());
  return keys;
}

// A 48 x 48 MovingAI map: a wall round the edge and a block in the middle.
inline void WriteMap(const fs::path& path) {
  std::ofstream out(path);
  out << "type octile\nheight 48\nwidth 48\nmap\n";
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 48; ++x) {
      const bool wall =
          x == 0 || y == 0 || x == 47 || y == 47 || (x >= 20 && x < 28 && y >= 20 && y < 28);
      out << (wall ? '@' : '.');
    }
    out << '\n';
  }
}

class ToolsJsonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(dir_.path().empty());
    map_path_ = dir_.path() / (kAwkward + ".map");
    WriteMap(map_path_);
  }
  TempDir dir_;
  fs::path map_path_;
};

}  // namespace lcplan::tools_test

#endif  // LCPLAN_TESTS_TOOLS_RUN_TOOL_H_
