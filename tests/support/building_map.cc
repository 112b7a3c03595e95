#include "tests/support/building_map.h"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <fstream>

namespace lcplan::testing {
namespace {

constexpr uint8_t kFree = 254, kOccupied = 0, kUnknown = 205;
constexpr double kWallM = 0.15;
constexpr double kDoorM = 1.0;
// Local metres (from the lower-left corner): corridor band and room dividers.
constexpr double kCorridorLowM = 6.0, kCorridorHighM = 8.0;
constexpr double kDividersM[] = {5.2, 9.8, 14.4, 19.0};
constexpr double kRoomCentresM[] = {2.9, 7.5, 12.1, 16.7, 21.3};

bool In(double v, double lo, double hi) { return v >= lo && v < hi; }

// The gray value at local position (lx, ly), metres.
uint8_t ValueAt(double lx, double ly) {
  if (lx < 0.5 || lx >= 23.5 || ly < 0.5 || ly >= 13.5) return kUnknown;  // never scanned
  if (lx < 0.5 + kWallM || lx >= 23.5 - kWallM || ly < 0.5 + kWallM || ly >= 13.5 - kWallM) {
    return kOccupied;  // outer wall
  }
  const bool south_wall = In(ly, kCorridorLowM - kWallM, kCorridorLowM);
  const bool north_wall = In(ly, kCorridorHighM, kCorridorHighM + kWallM);
  if (south_wall || north_wall) {
    for (double c : kRoomCentresM) {
      if (In(lx, c - kDoorM / 2, c + kDoorM / 2)) return kFree;  // a door
    }
    return kOccupied;
  }
  if (!In(ly, kCorridorLowM, kCorridorHighM)) {
    for (double d : kDividersM) {
      if (In(lx, d, d + kWallM)) return kOccupied;
    }
  }
  // Furniture: a table in the corner of every south room, a cabinet in the north rooms, and a
  // pocket the scanner never saw in the second north room.
  for (double c : kRoomCentresM) {
    if (In(lx, c + 0.6, c + 1.8) && In(ly, 1.2, 2.0)) return kOccupied;
    if (In(lx, c - 2.0, c - 1.4) && In(ly, 12.2, 12.9)) return kOccupied;
  }
  if (In(lx, 8.5, 9.1) && In(ly, 9.0, 9.6)) return kUnknown;
  return kFree;
}

void PutU8(std::string* out, const std::vector<uint8_t>& pixels) {
  out->append(reinterpret_cast<const char*>(pixels.data()), pixels.size());
}

}  // namespace

BuildingMap MakeBuildingMap() {
  BuildingMap m;
  m.pixels.resize(static_cast<size_t>(m.width_px) * m.height_px);
  for (int iy = 0; iy < m.height_px; ++iy) {
    const double ly = (m.height_px - 1 - iy + 0.5) * m.resolution_m;  // image row 0 is the top
    for (int ix = 0; ix < m.width_px; ++ix) {
      m.pixels[static_cast<size_t>(iy) * m.width_px + ix] =
          ValueAt((ix + 0.5) * m.resolution_m, ly);
    }
  }
  auto at = [&](double lx, double ly) {
    return BuildingMap::Point{m.origin_x_m + lx, m.origin_y_m + ly};
  };
  m.places = {at(2.0, 7.0), at(21.3, 3.0), at(7.5, 11.0), at(16.7, 10.5), at(12.1, 4.0)};
  return m;
}

std::string ToPgmP5(const BuildingMap& map) {
  std::string out = "P5\n# CREATOR: lcplan tests (building floor plan)\n" +
                    std::to_string(map.width_px) + " " + std::to_string(map.height_px) + "\n255\n";
  PutU8(&out, map.pixels);
  return out;
}

std::string ToPgmP2(const BuildingMap& map) {
  std::string out =
      "P2\n" + std::to_string(map.width_px) + " " + std::to_string(map.height_px) + "\n255\n";
  for (int iy = 0; iy < map.height_px; ++iy) {
    for (int ix = 0; ix < map.width_px; ++ix) {
      out += std::to_string(map.pixels[static_cast<size_t>(iy) * map.width_px + ix]);
      out += ix + 1 == map.width_px ? '\n' : ' ';
    }
  }
  return out;
}

std::string ToPng(const BuildingMap& map) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(map.width_px);
  png.height = static_cast<png_uint_32>(map.height_px);
  png.format = PNG_FORMAT_GRAY;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, map.pixels.data(), 0, nullptr)) {
    return "";
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, map.pixels.data(), 0, nullptr)) {
    return "";
  }
  out.resize(size);
  return out;
}

std::string RosYaml(const BuildingMap& map, const std::string& image) {
  char origin[96];
  std::snprintf(origin, sizeof(origin), "[%.17g, %.17g, 0.0]", map.origin_x_m, map.origin_y_m);
  char resolution[32];
  std::snprintf(resolution, sizeof(resolution), "%.17g", map.resolution_m);
  return "image: " + image + "\nresolution: " + resolution + "\norigin: " + origin +
         "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

void WriteBuildingMapFiles(const BuildingMap& map, const std::filesystem::path& dir,
                           const std::string& stem) {
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
  };
  write(stem + ".pgm", ToPgmP5(map));
  write(stem + ".png", ToPng(map));
  write(stem + ".yaml", RosYaml(map, stem + ".pgm"));
  write(stem + "_png.yaml", RosYaml(map, stem + ".png"));
}

}  // namespace lcplan::testing
