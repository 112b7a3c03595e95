// libFuzzer target: bytes -> PlanRequest / PredictRequest -> a real lcplan-server's validation ->
// a plan of at most a few dozen iterations on the small bundled map -> the answer, whose status
// code and content are checked (request_path.h).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/server/request_path.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lcplan::fuzz::RunInput(data, size);
  return 0;
}

// The replay program's end (replay_main.cc): stop the servers before static destructors run.
extern "C" void LcplanFuzzReplayDone() { lcplan::fuzz::StopServers(); }
