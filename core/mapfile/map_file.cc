#include "lcplan/mapfile/map_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace lcplan::mapfile {
namespace {

absl::string_view Sv(std::string_view s) { return absl::string_view(s.data(), s.size()); }

std::string LowerExtension(std::string_view path) {
  std::string ext = std::filesystem::path(std::string(path)).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Free iff ROS would give the pixel occupancy 0 (map_file.h).
bool IsFree(uint16_t color_sum, int channels, const OccupancyRule& rule) {
  double v = static_cast<double>(color_sum) / channels;
  if (rule.negate) v = 255.0 - v;
  if (rule.mode == OccupancyMode::kRaw) return v == 0.0;
  const double p = (255.0 - v) / 255.0;
  return !(p > rule.occupied_thresh) && p < rule.free_thresh;
}

// The file at `path` when it is a regular file (after links) of at most max_bytes; its size is
// checked before a byte is read. kFailedPrecondition naming the path otherwise.
absl::StatusOr<std::string> ReadRegularFile(const std::string& path, int64_t max_bytes) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status)) {
    if (!std::filesystem::is_regular_file(status)) {
      return absl::FailedPreconditionError(absl::StrCat(path, ": not a regular file"));
    }
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > static_cast<std::uintmax_t>(max_bytes)) {
      return absl::FailedPreconditionError(absl::StrCat(path, ": ", size, " bytes, more than the ",
                                                        max_bytes, " bytes a map file may have"));
    }
  }
  return map::ReadFileToString(path);  // kNotFound naming the path when it cannot be opened
}

absl::Status Prefixed(std::string_view source, const absl::Status& s) {
  return absl::Status(s.code(), absl::StrCat(Sv(source), ": ", s.message()));
}

absl::StatusOr<LoadedMap> LoadRos(const std::string& path, const LoadOptions& options) {
  if (options.resolution_m != 0.0 || options.origin.x_m != 0.0 || options.origin.y_m != 0.0) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": a ROS map's YAML gives its resolution and origin; do not give them too"));
  }
  LoadedMap out;
  out.format = MapFormat::kRosYaml;
  absl::StatusOr<std::string> yaml_text = ReadRegularFile(path, options.max_file_bytes);
  if (!yaml_text.ok()) return yaml_text.status();
  absl::StatusOr<RosMapYaml> yaml = ParseRosMapYaml(*yaml_text, path);
  if (!yaml.ok()) return yaml.status();
  std::filesystem::path image_path(yaml->image);
  if (image_path.is_relative()) image_path = std::filesystem::path(path).parent_path() / image_path;
  const std::string image_file = image_path.string();
  absl::StatusOr<std::string> image_bytes = ReadRegularFile(image_file, options.max_file_bytes);
  if (!image_bytes.ok()) {
    return absl::Status(image_bytes.status().code(),
                        absl::StrCat(path, ": image: ", image_bytes.status().message()));
  }
  absl::StatusOr<RasterImage> image =
      DecodeImage(*image_bytes, image_file, options.max_image_pixels);
  if (!image.ok()) return image.status();
  absl::StatusOr<map::GridMap> grid =
      GridFromImage(*image, std::filesystem::path(path).stem().string(), yaml->resolution_m,
                    yaml->origin, yaml->rule, path);
  if (!grid.ok()) return grid.status();
  out.map = *std::move(grid);
  out.files = {path, image_file};
  out.bytes = *std::move(yaml_text) + *image_bytes;
  return out;
}

absl::StatusOr<LoadedMap> LoadImage(const std::string& path, MapFormat format,
                                    const LoadOptions& options) {
  if (!(options.resolution_m > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat(path,
                     ": an occupancy image needs a resolution (metres per pixel; lcplan-prep: "
                     "--resolution-m), or a ROS map YAML that names it"));
  }
  LoadedMap out;
  out.format = format;
  absl::StatusOr<std::string> bytes = ReadRegularFile(path, options.max_file_bytes);
  if (!bytes.ok()) return bytes.status();
  absl::StatusOr<RasterImage> image = format == MapFormat::kPng
                                          ? DecodePng(*bytes, path, options.max_image_pixels)
                                          : DecodePgm(*bytes, path, options.max_image_pixels);
  if (!image.ok()) return image.status();
  absl::StatusOr<map::GridMap> grid =
      GridFromImage(*image, std::filesystem::path(path).stem().string(), options.resolution_m,
                    options.origin, OccupancyRule{}, path);
  if (!grid.ok()) return grid.status();
  out.map = *std::move(grid);
  out.files = {path};
  out.bytes = *std::move(bytes);
  return out;
}

absl::StatusOr<LoadedMap> LoadMovingAi(const std::string& path, const LoadOptions& options) {
  if (options.origin.x_m != 0.0 || options.origin.y_m != 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": a MovingAI map lies at the origin (0, 0); do not give an origin"));
  }
  LoadedMap out;
  absl::StatusOr<std::string> text = ReadRegularFile(path, options.max_file_bytes);
  if (!text.ok()) return text.status();
  const double resolution =
      options.resolution_m == 0.0 ? map::kDefaultResolutionM : options.resolution_m;
  absl::StatusOr<map::GridMap> grid = map::ParseMovingAiMap(*text, path, resolution);
  if (!grid.ok()) return grid.status();
  out.map = *std::move(grid);
  out.files = {path};
  out.bytes = *std::move(text);
  return out;
}

}  // namespace

absl::StatusOr<MapFormat> FormatOfPath(std::string_view path) {
  const std::string ext = LowerExtension(path);
  if (ext == ".map") return MapFormat::kMovingAi;
  if (ext == ".yaml" || ext == ".yml") return MapFormat::kRosYaml;
  if (ext == ".png") return MapFormat::kPng;
  if (ext == ".pgm") return MapFormat::kPgm;
  return absl::InvalidArgumentError(absl::StrCat(
      Sv(path), ": unknown map format '", ext,
      "' (known: .map MovingAI, .yaml/.yml ROS map_server, .png/.pgm occupancy image)"));
}

absl::StatusOr<std::vector<uint8_t>> BlockedCells(const RasterImage& image,
                                                  const OccupancyRule& rule) {
  const auto in_unit = [](double t) { return t >= 0.0 && t <= 1.0; };
  if (!in_unit(rule.occupied_thresh) || !in_unit(rule.free_thresh) ||
      !(rule.free_thresh < rule.occupied_thresh)) {
    return absl::InvalidArgumentError(absl::StrCat("thresholds free ", rule.free_thresh,
                                                   " / occupied ", rule.occupied_thresh,
                                                   " must lie in [0, 1] with free < occupied"));
  }
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  if (image.width < 1 || image.height < 1 || image.color_sum.size() != pixels ||
      (image.color_channels != 1 && image.color_channels != 3)) {
    return absl::InvalidArgumentError(absl::StrCat("image of ", image.width, "x", image.height,
                                                   " has ", image.color_sum.size(), " pixels"));
  }
  std::vector<uint8_t> blocked(pixels);
  for (int iy = 0; iy < image.height; ++iy) {
    const size_t row = static_cast<size_t>(image.height - 1 - iy);  // image row 0 is the top
    for (int x = 0; x < image.width; ++x) {
      const uint16_t sum = image.color_sum[static_cast<size_t>(iy) * image.width + x];
      blocked[row * image.width + x] = IsFree(sum, image.color_channels, rule) ? 0 : 1;
    }
  }
  return blocked;
}

absl::StatusOr<map::GridMap> GridFromImage(const RasterImage& image, std::string name,
                                           double resolution_m, const map::MapOrigin& origin,
                                           const OccupancyRule& rule, std::string_view source) {
  absl::StatusOr<std::vector<uint8_t>> blocked = BlockedCells(image, rule);
  if (!blocked.ok()) return Prefixed(source, blocked.status());
  absl::StatusOr<map::GridMap> grid = map::GridMap::Create(
      std::move(name), image.width, image.height, resolution_m, *std::move(blocked), origin);
  if (!grid.ok()) return Prefixed(source, grid.status());
  return grid;
}

absl::StatusOr<LoadedMap> LoadMapFile(const std::string& path, const LoadOptions& options) {
  absl::StatusOr<MapFormat> format = FormatOfPath(path);
  if (!format.ok()) return format.status();
  switch (*format) {
    case MapFormat::kMovingAi:
      return LoadMovingAi(path, options);
    case MapFormat::kRosYaml:
      return LoadRos(path, options);
    case MapFormat::kPng:
    case MapFormat::kPgm:
      return LoadImage(path, *format, options);
  }
  return absl::InternalError("unreachable");
}

}  // namespace lcplan::mapfile
