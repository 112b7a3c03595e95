// Occupancy grid maps in the MovingAI format (.map) and their scenario files (.scen).
//
// World frame: x to the right, y up, origin at the map's BOTTOM-LEFT corner, metres. Cells are
// indexed (col, row) with row 0 at the BOTTOM (the .map file's LAST text line) and stored
// row-major: index = row * width + col. Cell (col, row) covers [col, col + 1) x [row, row + 1)
// times resolution_m; its centre is ((col + 0.5) * res, (row + 0.5) * res). This matches the
// MapBundle message in proto/lcplan/v1/artifacts.proto.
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

class GridMap {
 public:
  GridMap() = default;
  // `blocked` has width * height entries, row-major with row 0 at the bottom, nonzero = blocked.
  // Errors: kInvalidArgument (sizes out of range or inconsistent, resolution not positive/finite).
  static absl::StatusOr<GridMap> Create(std::string name, int width_cells, int height_cells,
                                        double resolution_m, std::vector<uint8_t> blocked);

  // The map's name: the file stem of its source ("Berlin_1_512").
  const std::string& name() const { return name_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_m() const { return resolution_m_; }
  double width_m() const { return width_ * resolution_m_; }
  double height_m() const { return height_ * resolution_m_; }
  size_t cell_count() const { return static_cast<size_t>(width_) * height_; }
  size_t free_cells() const { return free_cells_; }

  bool InBounds(int col, int row) const {
    return col >= 0 && row >= 0 && col < width_ && row < height_;
  }
  size_t Index(int col, int row) const { return static_cast<size_t>(row) * width_ + col; }
  // Cells outside the map count as blocked.
  bool IsBlocked(int col, int row) const {
    return !InBounds(col, row) || blocked_[Index(col, row)] != 0;
  }
  // One byte per cell (1 blocked, 0 free), row-major, row 0 at the bottom.
  const std::vector<uint8_t>& occupancy() const { return blocked_; }

  // World <-> cell. WorldToCell returns false (leaving outputs alone) outside [0, width_m) x
  // [0, height_m) or for non-finite input.
  bool WorldToCell(double x_m, double y_m, int* col, int* row) const;
  double CellCenterX(int col) const { return (col + 0.5) * resolution_m_; }
  double CellCenterY(int row) const { return (row + 0.5) * resolution_m_; }

 private:
  std::string name_;
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = kDefaultResolutionM;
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
