// libFuzzer target: loading a map bundle never crashes, whatever the bytes, and fails only with
// the loader's documented codes (DATA_LOSS: not an artifact / corrupt; FAILED_PRECONDITION: wrong
// version or obstacle model; INVALID_ARGUMENT: malformed fields); any other code aborts. The
// first byte picks the path: odd = a whole artifact file (envelope checks, then the payload),
// even = a raw MapBundle payload, so that the fuzzer also reaches the field validation behind the
// CRC. Seeds: tests/fuzz/corpus/bundle-loader (small bundles of Berlin_0_256).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "lcplan/artifact/artifact.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/v1/artifacts.pb.h"

namespace {

void CheckCode(const absl::Status& s) {
  switch (s.code()) {
    case absl::StatusCode::kOk:
    case absl::StatusCode::kDataLoss:
    case absl::StatusCode::kFailedPrecondition:
    case absl::StatusCode::kInvalidArgument:
      return;
    default:
      std::fprintf(stderr, "bundle loader: unexpected status %s\n", s.ToString().c_str());
      std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) {
    CheckCode(lcplan::bundle::DecodeBundle(bytes, "fuzz.lcmap").status());
  } else {
    lcplan::v1::MapBundle proto;
    if (proto.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
      // Past the obstacle-model check, so the fuzzer reaches the field validation.
      proto.set_obstacle_model(lcplan::v1::OBSTACLE_MODEL_SQUARES);
      CheckCode(lcplan::bundle::Bundle::FromProto(proto, "fuzz.lcmap").status());
    }
  }
  return 0;
}
