// libFuzzer target: the experiment config parser (YAML, or JSON as YAML) never crashes, whatever
// the bytes. A refusal names what is wrong (a non-empty error); an accepted config is complete
// (maps, robots, planners, seeds and problems for every map), its canonical JSON is valid JSON,
// and it expands to exactly robots x maps x problems x seeds x blossom sizes runs (checked when
// that product is at most kMaxExpandedRuns). problems_file resolves against
// tests/fuzz/client/experiment_config, whose problems.yaml has the maps and problem counts of
// bench/experiments/problems.yaml in a quarter of the text: that file is no fuzzed input but was
// parsed again on every execution naming it, which took about 60 % of the target's time on its
// corpus (the shipped problems.yaml is itself a seed, so its text is still fuzzed). Seeds:
// bench/experiments/*.yaml and tests/fuzz/corpus/experiment-config.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "client/experiment/config.h"
#include "nlohmann/json.hpp"

namespace {

namespace ex = lcplan::client::experiment;

// ExpandRuns is checked on configs of at most this many runs. Each run holds three strings: in
// the ASan + libFuzzer build, a process running bench/experiments/paper.yaml (21,600 runs) once
// took 3.9 s against 1.0 s for a refused config, and ExpandRuns (with the page faults of its
// growing vector) was 71 % of the target's own profile while fuzzing from the seeds, which
// kept the target below 300 executions/s under a cap of 1e5. Small products exercise the same
// loops.
constexpr double kMaxExpandedRuns = 1000;

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "experiment config: %s\n", what);
  std::abort();
}

void CheckAccepted(const ex::ExperimentConfig& c) {
  if (c.maps.empty() || c.robots.empty() || c.planners.empty() || c.seeds.empty()) {
    Fail("accepted a config without maps, robots, planners or seeds");
  }
  double blossoms = 0;
  for (const ex::PlannerSpec& p : c.planners) blossoms += static_cast<double>(p.blossom.size());
  double runs =
      static_cast<double>(c.robots.size()) * static_cast<double>(c.seeds.size()) * blossoms;
  double problems = 0;
  for (const std::string& m : c.maps) {
    const auto it = c.problems.find(m);
    if (it == c.problems.end() || it->second.empty()) Fail("accepted a map without problems");
    problems += static_cast<double>(it->second.size());
  }
  runs *= problems;
  if (!nlohmann::json::accept(ex::CanonicalJson(c))) Fail("canonical JSON is not JSON");
  if (runs <= kMaxExpandedRuns && static_cast<double>(ex::ExpandRuns(c).size()) != runs) {
    Fail("ExpandRuns does not make every combination once");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const absl::StatusOr<ex::ExperimentConfig> config =
      ex::ParseConfig(text, LCPLAN_SOURCE_DIR "/tests/fuzz/client/experiment_config");
  if (config.ok()) {
    CheckAccepted(*config);
  } else if (config.status().message().empty()) {
    Fail("refused without an error message");
  }
  return 0;
}
