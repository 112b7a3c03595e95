// libFuzzer target: the ROS map_server YAML parser, the PGM and PNG decoders and the occupancy
// rule never crash and fail only with kInvalidArgument; a map they accept is consistent. The first
// byte picks the input: 0 = YAML, 1 = PGM, 2 = PNG, 3 = a YAML line, a NUL, then an image (both
// parsed, then the image becomes a GridMap under the YAML's rule, resolution and origin). Images
// are capped at 2^20 pixels so that a header claiming a huge image costs little. Seeds:
// tests/fuzz/corpus/ros-map.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "lcplan/map/distance_field.h"
#include "lcplan/mapfile/map_file.h"

namespace {

constexpr int64_t kMaxPixels = int64_t{1} << 20;

void CheckCode(const absl::Status& s) {
  if (s.ok() || s.code() == absl::StatusCode::kInvalidArgument) return;
  std::fprintf(stderr, "ros map: unexpected status %s\n", s.ToString().c_str());
  std::abort();
}

void CheckImage(const absl::StatusOr<lcplan::mapfile::RasterImage>& image) {
  CheckCode(image.status());
  if (!image.ok()) return;
  const size_t pixels = static_cast<size_t>(image->width) * image->height;
  if (image->color_sum.size() != pixels) std::abort();
  for (uint16_t v : image->color_sum) {
    if (v > 255 * image->color_channels) std::abort();
  }
}

void CheckGrid(const lcplan::mapfile::RasterImage& image, const lcplan::mapfile::RosMapYaml& yaml) {
  absl::StatusOr<lcplan::map::GridMap> grid = lcplan::mapfile::GridFromImage(
      image, "fuzz", yaml.resolution_m, yaml.origin, yaml.rule, "fuzz.yaml");
  CheckCode(grid.status());
  if (!grid.ok()) return;
  if (grid->width() != image.width || grid->height() != image.height) std::abort();
  // Every cell centre maps back to its own cell through the map's frame.
  const lcplan::map::GridFrame& f = grid->frame();
  for (int row : {0, grid->height() - 1}) {
    for (int col : {0, grid->width() - 1}) {
      int c = -1, r = -1;
      if (!f.WorldToCell(f.CellCenterX(col), f.CellCenterY(row), &c, &r) || c != col || r != row) {
        std::abort();
      }
    }
  }
  if (grid->cell_count() <= 4096) {
    const lcplan::map::DistanceField field = lcplan::map::DistanceField::Compute(*grid);
    if (field.clearance().size() != grid->cell_count()) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 4) {
    case 0:
      CheckCode(lcplan::mapfile::ParseRosMapYaml(bytes, "fuzz.yaml").status());
      break;
    case 1:
      CheckImage(lcplan::mapfile::DecodePgm(bytes, "fuzz.pgm", kMaxPixels));
      break;
    case 2:
      CheckImage(lcplan::mapfile::DecodePng(bytes, "fuzz.png", kMaxPixels));
      break;
    default: {
      const size_t nul = bytes.find('\0');
      if (nul == std::string_view::npos) return 0;
      absl::StatusOr<lcplan::mapfile::RosMapYaml> yaml =
          lcplan::mapfile::ParseRosMapYaml(bytes.substr(0, nul), "fuzz.yaml");
      CheckCode(yaml.status());
      absl::StatusOr<lcplan::mapfile::RasterImage> image =
          lcplan::mapfile::DecodeImage(bytes.substr(nul + 1), "fuzz.img", kMaxPixels);
      CheckImage(image);
      if (yaml.ok() && image.ok()) CheckGrid(*image, *yaml);
    }
  }
  return 0;
}
