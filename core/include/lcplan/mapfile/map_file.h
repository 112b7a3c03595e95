// The map files robots have, read into a map::GridMap that keeps the file's origin:
//   * MovingAI .map text (map/grid_map.h): origin (0, 0), resolution given by the caller;
//   * ROS map_server maps: a YAML file (.yaml / .yml) naming a PGM or PNG image;
//   * plain occupancy images (.png, .pgm): resolution (and optionally origin) given by the caller,
//     occupancy as a ROS map with the default OccupancyRule.
//
// ROS map_server YAML (every key but `mode` required; other keys are ignored):
//   image: building.pgm          # relative to the YAML's directory, or absolute
//   resolution: 0.05             # metres per pixel, > 0
//   origin: [-12.5, -7.3, 0.0]   # world pose of the image's LOWER-LEFT corner: x m, y m, yaw rad
//   negate: 0                    # 0/1 or false/true
//   occupied_thresh: 0.65        # in [0, 1]
//   free_thresh: 0.196           # in [0, 1], < occupied_thresh
//   mode: trinary                # optional: trinary (default) | scale | raw
// A yaw other than 0 is refused (kInvalidArgument naming `origin`): rotated maps are not supported.
//
// Occupancy (ROS map_server's image loader): a pixel's value v is the mean of its colour channels
// (alpha excluded), 0..255; with negate, v = 255 - v. trinary and scale: p = (255 - v) / 255;
// p > occupied_thresh is occupied, p < free_thresh free, anything between unknown (trinary) or a
// cost (scale). raw: v itself is the occupancy value, 0 free. A cell is FREE only when ROS would
// call it free (occupancy 0); occupied, unknown and cost cells are all blocked. So alpha never
// changes the result. Image row 0 is the TOP of the map (the largest y); GridMap row 0 is the
// bottom, so row = height - 1 - image row.
//
// Images: PGM P5 (binary) and P2 (ASCII), maxval 1..255 (values scaled to 0..255 as
// round(255 * value / maxval); 16-bit PGM is refused), '#' comments in the header; PNG of any
// colour type and depth, decoded by libpng's simplified API to 8-bit gray or RGB (+ alpha).
//
// Errors: kInvalidArgument with a message that starts with the file's name and names the field
// or line ("building.yaml:3: resolution: ..."), kNotFound for a missing file. Never a crash,
// whatever the input. Thread-safety: pure functions.
#ifndef LCPLAN_MAPFILE_MAP_FILE_H_
#define LCPLAN_MAPFILE_MAP_FILE_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/map/grid_map.h"

namespace lcplan::mapfile {

enum class MapFormat { kMovingAi, kRosYaml, kPng, kPgm };

// The format of `path` by its extension, case-insensitive: .map, .yaml / .yml, .png, .pgm.
// kInvalidArgument naming the path and the known extensions otherwise.
absl::StatusOr<MapFormat> FormatOfPath(std::string_view path);

enum class OccupancyMode { kTrinary, kScale, kRaw };

// How pixel values become occupancy (the ROS YAML's keys; defaults: map_saver's values).
struct OccupancyRule {
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  bool negate = false;
  OccupancyMode mode = OccupancyMode::kTrinary;
};

// A decoded image: row 0 at the TOP. color_sum[i] is the sum of pixel i's colour channels
// (alpha excluded): 0..255 * color_channels.
struct RasterImage {
  int width = 0;
  int height = 0;
  int color_channels = 1;  // 1 (gray) or 3 (RGB)
  std::vector<uint16_t> color_sum;
};

// Largest image accepted, pixels (width and height are also each <= kMaxMapDimensionCells).
inline constexpr int64_t kDefaultMaxImagePixels =
    int64_t{map::kMaxMapDimensionCells} * map::kMaxMapDimensionCells;

// Decoders; `source` names the input in messages. Errors: kInvalidArgument (wrong magic, bad or
// missing header number with its line, maxval outside 1..255, truncated pixels, a value above
// maxval, a PNG libpng refuses, more than max_pixels).
absl::StatusOr<RasterImage> DecodePgm(std::string_view bytes, std::string_view source,
                                      int64_t max_pixels = kDefaultMaxImagePixels);
absl::StatusOr<RasterImage> DecodePng(std::string_view bytes, std::string_view source,
                                      int64_t max_pixels = kDefaultMaxImagePixels);
// DecodePng or DecodePgm by the first bytes (PNG signature, else PGM).
absl::StatusOr<RasterImage> DecodeImage(std::string_view bytes, std::string_view source,
                                        int64_t max_pixels = kDefaultMaxImagePixels);

// The rule applied to every pixel (above). kInvalidArgument for a rule whose thresholds are not
// in [0, 1] with free_thresh < occupied_thresh.
absl::StatusOr<std::vector<uint8_t>> BlockedCells(const RasterImage& image,
                                                  const OccupancyRule& rule);

// A ROS map_server YAML file's contents.
struct RosMapYaml {
  std::string image;  // as written
  double resolution_m = 0.0;
  map::MapOrigin origin;
  OccupancyRule rule;
};

// Parses the YAML text (keys above). Errors: kInvalidArgument "<source>:<line>: <key>: <what>"
// (missing key, not a number, NaN/inf, resolution <= 0, thresholds outside [0, 1], free_thresh
// >= occupied_thresh, origin not three numbers or yaw != 0, unknown mode) or "<source>: ..." when
// the text is not a YAML mapping.
absl::StatusOr<RosMapYaml> ParseRosMapYaml(std::string_view text, std::string_view source);

// The GridMap of a decoded image: `name`, the image's size, `resolution_m`, `origin`, `rule`.
// Errors as GridMap::Create and BlockedCells, prefixed with `source`.
absl::StatusOr<map::GridMap> GridFromImage(const RasterImage& image, std::string name,
                                           double resolution_m, const map::MapOrigin& origin,
                                           const OccupancyRule& rule, std::string_view source);

struct LoadOptions {
  // .map and plain images: metres per cell (0: kDefaultResolutionM for .map, required for an
  // image). A ROS YAML brings its own; giving one too is an error.
  double resolution_m = 0.0;
  // Plain images only (a ROS YAML brings its own; .map is at (0, 0)): where the image's
  // lower-left corner lies, metres.
  map::MapOrigin origin;
  int64_t max_image_pixels = kDefaultMaxImagePixels;
  // The largest file read (the YAML, its image, a plain image or a .map), bytes; only regular
  // files are read (a YAML's `image: /dev/zero` is refused, naming the key), their size checked
  // before reading. 256 MiB: a 16384 x 16384 8-bit PGM.
  int64_t max_file_bytes = int64_t{256} << 20;
};

struct LoadedMap {
  map::GridMap map;
  MapFormat format = MapFormat::kMovingAi;
  // The files read, in order (a ROS map: the YAML, then its image), and their bytes
  // concatenated in that order (what a bundle's source digest covers).
  std::vector<std::string> files;
  std::string bytes;
};

// Reads the map at `path` by its format (FormatOfPath). The map's name is the file's stem (a ROS
// map: the YAML's). Errors: kNotFound (a missing file, the YAML's image included, naming it),
// kInvalidArgument as above, or an option that does not fit the format (naming the flag's
// meaning, e.g. "an image needs a resolution").
absl::StatusOr<LoadedMap> LoadMapFile(const std::string& path, const LoadOptions& options);

}  // namespace lcplan::mapfile

#endif  // LCPLAN_MAPFILE_MAP_FILE_H_
