// libFuzzer target: arbitrary bytes through the model loader (artifact envelope + ControllerModel
// checks); whatever loads must predict and sample in bounds, and failures carry only the loader's
// codes (DATA_LOSS, FAILED_PRECONDITION, INVALID_ARGUMENT); anything else aborts.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string_view>

#include "lcplan/artifact/artifact.h"
#include "lcplan/learn/controller.h"

namespace {

void CheckFailureCode(const absl::Status& s) {
  switch (s.code()) {
    case absl::StatusCode::kDataLoss:
    case absl::StatusCode::kFailedPrecondition:
    case absl::StatusCode::kInvalidArgument:
      return;
    default:
      std::fprintf(stderr, "model loader: unexpected status %s\n", s.ToString().c_str());
      std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lcplan::v1::ControllerModel model;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // Both the raw envelope path and a bare payload (so the fuzzer reaches the content checks).
  if (const absl::Status s = lcplan::artifact::DecodeArtifact(bytes, "fuzz", &model); !s.ok()) {
    CheckFailureCode(s);
    model.Clear();
    if (!model.ParseFromArray(data, static_cast<int>(size))) return 0;
  }
  auto c = lcplan::learn::Controller::FromProto(model, "fuzz");
  if (!c.ok()) {
    CheckFailureCode(c.status());
    return 0;
  }
  std::mt19937_64 rng(size);
  const double m = (*c)->robot().control_max();
  for (int i = 0; i < 8; ++i) {
    const lcplan::dynamics::State from{1.0 * i, -2.0, 0.3 * i, 0.1, -0.1};
    const lcplan::dynamics::State to = (*c)->SampleWaypoint(from, rng);
    const lcplan::learn::Prediction p = (*c)->Predict(from, to);
    if (!(std::abs(p.control.left) <= m) || !(std::abs(p.control.right) <= m) ||
        p.steps < (*c)->min_steps() || p.steps > (*c)->max_steps()) {
      std::abort();
    }
  }
  return 0;
}
