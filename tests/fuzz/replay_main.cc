// Replays a fuzz target's corpus without libFuzzer: calls LLVMFuzzerTestOneInput once per file.
// Arguments: files, or directories whose regular files (not recursively) are all inputs. A target
// that finds something wrong aborts, which fails the run. Exit 1 when no input was found. A target
// that starts threads defines LcplanFuzzReplayDone to stop them; it is called before main returns,
// so that no static destructor runs while such a thread lives.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
extern "C" void LcplanFuzzReplayDone() __attribute__((weak));

namespace {

void Done() {
  if (LcplanFuzzReplayDone != nullptr) LcplanFuzzReplayDone();
}

void RunFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

}  // namespace

int main(int argc, char** argv) {
  int inputs = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg = argv[i];
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(arg)) {
      for (const auto& e : std::filesystem::directory_iterator(arg))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (std::filesystem::is_regular_file(arg)) {
      files.push_back(arg);
    } else {
      std::fprintf(stderr, "replay: %s is neither a file nor a directory\n", argv[i]);
      Done();
      return 1;
    }
    for (const auto& f : files) {
      RunFile(f);
      ++inputs;
    }
  }
  Done();
  std::printf("replay: %d inputs, no failure\n", inputs);
  return inputs > 0 ? 0 : 1;
}
