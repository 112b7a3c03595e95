// Occupancy grid maps in the MovingAI format (.map) and their scenario files (.scen).
//
// World frame: x to the right, y up, metres. The map's BOTTOM-LEFT corner lies at its origin
// (ox, oy): (0, 0) for MovingAI maps, the ROS map_server YAML's origin for those. Cells are
// indexed (col, row) with row 0 at the BOTTOM (the .map file's LAST text line) and stored
// row-major: index = row * width + col. Cell (col, row) covers [ox + col * res, ox + (col + 1) *
// res) x [oy + row * res, oy + (row + 1) * res); its centre is (ox + (col + 0.5) * res, oy + (row +
// 0.5) * res). Every world <-> cell conversion in lcplan goes through GridFrame below. This
// matches the MapBundle message in proto/lcplan/v1/artifacts.proto.
//
// .map syntax: "type <any>", "height H", "width W", "map", then H rows of W characters.
// '.', 'G', 'S' are free; '@', 'O', 'T', 'W' are blocked; anything else is an error. A '\r' before
// '\n' is accepted, and the newline after the last row is optional. 1 <= W, H <=
// kMaxMapDimensionCells.
//
// Thread-safety: GridMap is immutable after construction (all methods const): share freely.
// Failure behaviour: parsers return absl::InvalidArgumentError with "<name>:<line>: <what>";
// loaders return kNotFound for a missing file. Never a crash, whatever the input.
#ifndef LCPLAN_MAP_GRID_MAP_H_
#define LCPLAN_MAP_GRID_MAP_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace lcplan::map {

// Default size of a cell's side, metres (DESIGN.md §3).
inline constexpr double kDefaultResolutionM = 0.1;
// Largest accepted width or height, cells.
inline constexpr int kMaxMapDimensionCells = 16384;
// Smallest accepted cell size, metres (so that cell centres stay distinct at any origin).
inline constexpr double kMinResolutionM = 1e-4;
// Largest |coordinate| any part of a map may have, metres: medial-axis positions are stored as
// float, which is about 1 mm apart at 10 km.
inline constexpr double kMaxAbsCoordinateM = 10000.0;

// The world position of a map's bottom-left corner (cell (0, 0)'s lower-left corner), metres.
struct MapOrigin {
  double x_m = 0.0;
  double y_m = 0.0;
  friend bool operator==(const MapOrigin&, const MapOrigin&) = default;
};

// Where a grid's cells lie in the world (rule above): size, resolution and origin. A value type;
// immutable.
class GridFrame {
 public:
  GridFrame() = default;
  GridFrame(int width_cells, int height_cells, double resolution_m, MapOrigin origin = {})
      : width_(width_cells), height_(height_cells), resolution_m_(resolution_m), origin_(origin) {}

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_m() const { return resolution_m_; }
  const MapOrigin& origin() const { return origin_; }
  double width_m() const { return width_ * resolution_m_; }
  double height_m() const { return height_ * resolution_m_; }
  // The world extent [min_x_m, max_x_m) x [min_y_m, max_y_m).
  double min_x_m() const { return origin_.x_m; }
  double min_y_m() const { return origin_.y_m; }
  double max_x_m() const { return origin_.x_m + width_m(); }
  double max_y_m() const { return origin_.y_m + height_m(); }

  bool InBounds(int col, int row) const {
    return col >= 0 && row >= 0 && col < width_ && row < height_;
  }
  // Metres from the origin (x_m - origin.x_m): the map-local coordinate.
  double LocalX(double x_m) const { return x_m - origin_.x_m; }
  double LocalY(double y_m) const { return y_m - origin_.y_m; }
  // Continuous cell coordinates: cell (col, row) holds [col, col + 1) x [row, row + 1).
  double CellX(double x_m) const { return LocalX(x_m) / resolution_m_; }
  double CellY(double y_m) const { return LocalY(y_m) / resolution_m_; }
  // The cell holding (x, y); false (outputs left alone) outside the map or for non-finite input.
  bool WorldToCell(double x_m, double y_m, int* col, int* row) const {
    const double cx = CellX(x_m), cy = CellY(y_m);
    if (!(cx >= 0.0 && cy >= 0.0 && cx < width_ && cy < height_)) return false;
    *col = static_cast<int>(cx);
    *row = static_cast<int>(cy);
    return true;
  }
  double CellCenterX(int col) const { return origin_.x_m + (col + 0.5) * resolution_m_; }
  double CellCenterY(int row) const { return origin_.y_m + (row + 0.5) * resolution_m_; }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = kDefaultResolutionM;
  MapOrigin origin_;
};

class GridMap {
 public:
  GridMap() = default;
  // `blocked` has width * height entries, row-major with row 0 at the bottom, nonzero = blocked.
  // Errors: kInvalidArgument (sizes out of range or inconsistent, resolution not finite or below
  // kMinResolutionM,
  // origin not finite or the map reaching beyond kMaxAbsCoordinateM).
  static absl::StatusOr<GridMap> Create(std::string name, int width_cells, int height_cells,
                                        double resolution_m, std::vector<uint8_t> blocked,
                                        MapOrigin origin = {});

  // The map's name: the file stem of its source ("Berlin_1_512").
  const std::string& name() const { return name_; }
  const GridFrame& frame() const { return frame_; }
  int width() const { return frame_.width(); }
  int height() const { return frame_.height(); }
  double resolution_m() const { return frame_.resolution_m(); }
  const MapOrigin& origin() const { return frame_.origin(); }
  double width_m() const { return frame_.width_m(); }
  double height_m() const { return frame_.height_m(); }
  size_t cell_count() const { return static_cast<size_t>(width()) * height(); }
  size_t free_cells() const { return free_cells_; }

  bool InBounds(int col, int row) const { return frame_.InBounds(col, row); }
  size_t Index(int col, int row) const { return static_cast<size_t>(row) * width() + col; }
  // Cells outside the map count as blocked.
  bool IsBlocked(int col, int row) const {
    return !InBounds(col, row) || blocked_[Index(col, row)] != 0;
  }
  // One byte per cell (1 blocked, 0 free), row-major, row 0 at the bottom.
  const std::vector<uint8_t>& occupancy() const { return blocked_; }

  // World <-> cell, through frame() (GridFrame::WorldToCell: false outside the map).
  bool WorldToCell(double x_m, double y_m, int* col, int* row) const {
    return frame_.WorldToCell(x_m, y_m, col, row);
  }
  double CellCenterX(int col) const { return frame_.CellCenterX(col); }
  double CellCenterY(int row) const { return frame_.CellCenterY(row); }

 private:
  std::string name_;
  GridFrame frame_;
  std::vector<uint8_t> blocked_;
  size_t free_cells_ = 0;
};

// Parses .map text. `source_name` names the input in error messages ("Berlin_1_512.map") and its
// stem (without directories and the ".map" suffix) becomes GridMap::name().
absl::StatusOr<GridMap> ParseMovingAiMap(std::string_view text, std::string_view source_name,
                                         double resolution_m = kDefaultResolutionM);
// Reads and parses a .map file; messages name the path.
absl::StatusOr<GridMap> LoadMovingAiMap(const std::string& path,
                                        double resolution_m = kDefaultResolutionM);

// One line of a MovingAI .scen file ("version 1" header, then tab/space separated
// bucket, map, map width, map height, start x, start y, goal x, goal y, optimal length).
// MovingAI coordinates count x from the left and y from the TOP; here they are converted to
// (col, row) with row 0 at the bottom and to world metres at the cell centres.
struct ScenarioEntry {
  int bucket = 0;
  std::string map_file;  // e.g. "Berlin_1_512.map"
  int map_width_cells = 0;
  int map_height_cells = 0;
  int start_col = 0;
  int start_row = 0;
  int goal_col = 0;
  int goal_row = 0;
  double start_x_m = 0.0;
  double start_y_m = 0.0;
  double goal_x_m = 0.0;
  double goal_y_m = 0.0;
  // MovingAI's optimal octile path length for a POINT agent, converted to metres.
  double optimal_length_m = 0.0;
};

// Parses .scen text; every coordinate must lie inside the entry's map size. Errors name
// "<source_name>:<line>".
absl::StatusOr<std::vector<ScenarioEntry>> ParseScenarios(
    std::string_view text, std::string_view source_name, double resolution_m = kDefaultResolutionM);
absl::StatusOr<std::vector<ScenarioEntry>> LoadScenarios(const std::string& path,
                                                         double resolution_m = kDefaultResolutionM);

// Reads a whole file (kNotFound / kInternal naming the path). Shared by the loaders.
absl::StatusOr<std::string> ReadFileToString(const std::string& path);

}  // namespace lcplan::map

#endif  // LCPLAN_MAP_GRID_MAP_H_
