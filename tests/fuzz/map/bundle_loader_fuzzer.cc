// libFuzzer target: loading a map bundle never crashes, whatever the bytes. The first byte picks
// the path: odd = a whole artifact file (envelope checks, then the payload), even = a raw
// MapBundle payload, so that the fuzzer also reaches the field validation behind the CRC.
// Seed it with a small bundle, e.g. `lcplan-prep bundle data/maps/Boston_0_256.map -o seed`.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lcplan/artifact/artifact.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/v1/artifacts.pb.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) {
    (void)lcplan::bundle::DecodeBundle(bytes, "fuzz.lcmap");
  } else {
    lcplan::v1::MapBundle proto;
    if (proto.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
      // Past the obstacle-model check, so the fuzzer reaches the field validation.
      proto.set_obstacle_model(lcplan::v1::OBSTACLE_MODEL_SQUARES);
      (void)lcplan::bundle::Bundle::FromProto(proto, "fuzz.lcmap");
    }
  }
  return 0;
}
