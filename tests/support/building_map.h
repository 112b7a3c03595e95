// A small, real-looking building floor plan in the ROS map_server format, generated at test time:
// 24 m x 14 m at 0.05 m per pixel (480 x 280), origin (-12.5, -7.3) m, an east-west corridor
// (2 m wide) with five rooms on each side, 1 m doors, 0.15 m walls, some furniture, and a ring of
// unknown (never scanned) space outside the outer wall, as SLAM map savers write it: free 254,
// occupied 0, unknown 205.
#ifndef LCPLAN_TESTS_SUPPORT_BUILDING_MAP_H_
#define LCPLAN_TESTS_SUPPORT_BUILDING_MAP_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lcplan::testing {

struct BuildingMap {
  int width_px = 480;
  int height_px = 280;
  double resolution_m = 0.05;
  double origin_x_m = -12.5;
  double origin_y_m = -7.3;
  std::vector<uint8_t> pixels;  // row 0 at the TOP, width_px * height_px gray values
  // Poses in the map frame (metres): the corridor's west end, the far east room, a north room.
  struct Point {
    double x_m, y_m;
  };
  std::vector<Point> places;
};

// The floor plan (deterministic).
BuildingMap MakeBuildingMap();
// PGM P5 and P2 bytes, and PNG bytes (8-bit gray, libpng), of the map's pixels.
std::string ToPgmP5(const BuildingMap& map);
std::string ToPgmP2(const BuildingMap& map);
std::string ToPng(const BuildingMap& map);
// The map_server YAML naming `image` (trinary, negate 0, 0.65 / 0.196).
std::string RosYaml(const BuildingMap& map, const std::string& image);
// Writes `stem`.pgm, `stem`.png, `stem`.yaml (naming the PGM) and `stem`_png.yaml (naming the
// PNG) into `dir`.
void WriteBuildingMapFiles(const BuildingMap& map, const std::filesystem::path& dir,
                           const std::string& stem);

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_BUILDING_MAP_H_
