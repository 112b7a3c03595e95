// The --png picture (client/draw.h), rendered and read back pixel by pixel: the caption sits
// above the map (nothing covers its top row), the legend's path sample is what the path is drawn
// with (the speed ramp for speed-coloured paths), unknown cells of a ROS map are drawn apart from
// occupied ones and get a legend entry, and a map file of another size than the server's map is
// refused.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <tuple>

#include "client/draw.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lcplan/image/image.h"
#include "tests/support/temp_dir.h"

namespace lcplan::client {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using lcplan::testing::TempDir;

// Channel-wise within `tolerance` (anti-aliased edges, cairo's rounding).
bool Near(image::Rgb a, image::Rgb b, int tolerance = 3) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
         std::abs(a.b - b.b) <= tolerance;
}

std::tuple<int, int, int> Key(image::Rgb c) { return {c.r, c.g, c.b}; }

v1::MapInfo InfoOf(const std::string& name, int width, int height, double resolution_m) {
  v1::MapInfo info;
  info.set_name(name);
  info.set_width_cells(width);
  info.set_height_cells(height);
  info.set_resolution_m(resolution_m);
  info.set_radius_m(0.3);
  return info;
}

v1::ModelInfo ModelOf(const std::string& system) {
  v1::ModelInfo model;
  model.set_name(system);
  model.set_system(system);
  model.set_wheel_speed_max_mps(0.7);
  return model;
}

// A plan request from (x0, y0) to (x1, y1) and its answer: two samples along that line.
void StraightPlan(double x0, double y0, double x1, double y1, v1::PlanRequest* request,
                  v1::PlanResponse* response) {
  request->set_map("m");
  request->set_model("first_order");
  request->set_planner("dirt_ma");
  for (double v : {x0, y0, 0.0}) request->mutable_start()->add_values(v);
  request->mutable_goal()->set_x_m(x1);
  request->mutable_goal()->set_y_m(y1);
  request->mutable_goal()->set_tolerance_m(0.5);
  response->set_outcome(v1::OUTCOME_EXACT_SOLUTION);
  response->mutable_statistics()->set_cost_s(12.5);
  for (auto [t, x, y] : {std::tuple{0.0, x0, y0}, std::tuple{2.0, x1, y1}}) {
    v1::TimedState* s = response->mutable_trajectory()->add_samples();
    s->set_time_s(t);
    for (double v : {x, y, 0.0}) s->mutable_state()->add_values(v);
  }
}

// The picture's pixel at the centre of map cell (col, row) (row 0 at the bottom).
image::Rgb CellPixel(const image::Pixels& pixels, const Projection& p, const map::GridMap& grid,
                     int col, int row) {
  return pixels.at(static_cast<int>(p.X(grid.CellCenterX(col))),
                   static_cast<int>(p.Y(grid.CellCenterY(row))));
}

// A MovingAI map whose top row is all buildings and the rest free.
fs::path WriteTopWallMap(const fs::path& dir, int width, int height) {
  const fs::path path = dir / "wall.map";
  std::ofstream out(path);
  out << "type octile\nheight " << height << "\nwidth " << width << "\nmap\n";
  out << std::string(width, '@') << "\n";
  for (int r = 1; r < height; ++r) out << std::string(width, '.') << "\n";
  return path;
}

TEST(DrawTest, CaptionIsAboveTheMapAndCoversNoCell) {
  TempDir dir;
  const v1::MapInfo info = InfoOf("wall", 32, 16, 0.5);
  absl::StatusOr<DrawnMap> map = LoadDrawnMap(WriteTopWallMap(dir.path(), 32, 16).string(), info);
  ASSERT_TRUE(map.ok()) << map.status();
  v1::PlanRequest request;
  v1::PlanResponse response;
  StraightPlan(2, 2, 12, 3, &request, &response);
  const PlanPicture picture = DrawPlan(*map, info, ModelOf("first_order"), request, response);
  const image::Pixels pixels = picture.canvas.Render();
  const Projection& p = picture.projection;
  ASSERT_GE(p.top_px, 20.0) << "a header line above the map";
  // Every cell of the top row (all buildings, where the caption used to be) shows its colour.
  for (int col = 0; col < 32; ++col) {
    EXPECT_EQ(Key(CellPixel(pixels, p, map->grid, col, 15)), Key(kBlockedCellColor)) << col;
  }
  // The caption's ink is on the header line.
  int ink = 0;
  for (int y = 0; y < static_cast<int>(p.top_px); ++y) {
    for (int x = 0; x < pixels.width; ++x) ink += pixels.at(x, y).r < 100;
  }
  EXPECT_GT(ink, 100) << "no caption above the map";
}

// The legend alone, on a strip: the colours along the path sample's centre line.
std::set<std::tuple<int, int, int>> PathSampleColours(const LegendOptions& options,
                                                      image::Rgb* first, image::Rgb* last) {
  image::Canvas canvas(1400, 40);
  DrawLegend(10, 20, options, &canvas);
  const image::Pixels pixels = canvas.Render();
  std::set<std::tuple<int, int, int>> colours;
  for (int x = 12; x < 10 + static_cast<int>(kLegendPathSamplePx) - 2; ++x) {
    colours.insert(Key(pixels.at(x, 20)));
  }
  *first = pixels.at(12, 20);
  *last = pixels.at(10 + static_cast<int>(kLegendPathSamplePx) - 3, 20);
  return colours;
}

TEST(DrawTest, LegendPathSampleIsWhatThePathIsDrawnWith) {
  image::Rgb first, last;
  // Speed-coloured: the viridis ramp, slow (dark blue) to fast (yellow), not one teal.
  std::set<std::tuple<int, int, int>> colours =
      PathSampleColours({.sampled = true, .by_speed = true}, &first, &last);
  EXPECT_GE(colours.size(), 6u) << "a ramp, not one colour";
  EXPECT_TRUE(Near(first, image::Viridis(0.5 / 12), 12))
      << int(first.r) << "," << int(first.g) << "," << int(first.b);
  EXPECT_TRUE(Near(last, image::Viridis(11.5 / 12), 12))
      << int(last.r) << "," << int(last.g) << "," << int(last.b);
  // One colour: the path's.
  colours = PathSampleColours({.sampled = true}, &first, &last);
  EXPECT_EQ(colours.size(), 1u);
  EXPECT_TRUE(Near(first, kPathColor));
}

// A ROS map of 8 x 4 cells: a free interior, occupied left column, unknown right column (205,
// map_saver's unknown value).
fs::path WriteRosMapWithUnknown(const fs::path& dir) {
  std::string pixels;
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 8; ++x) pixels += static_cast<char>(x == 0 ? 0 : x == 7 ? 205 : 254);
  }
  std::ofstream(dir / "floor.pgm", std::ios::binary) << "P5\n8 4\n255\n" << pixels;
  const fs::path yaml = dir / "floor.yaml";
  std::ofstream(yaml) << "image: floor.pgm\nresolution: 0.5\norigin: [-1.0, -1.0, 0.0]\n"
                         "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return yaml;
}

TEST(DrawTest, UnknownCellsAreDrawnApartFromOccupiedOnesWithALegendEntry) {
  TempDir dir;
  const v1::MapInfo info = InfoOf("floor", 8, 4, 0.5);
  absl::StatusOr<DrawnMap> map = LoadDrawnMap(WriteRosMapWithUnknown(dir.path()).string(), info);
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(map->unknown_cells, 4u);
  for (int row = 0; row < 4; ++row) {
    EXPECT_TRUE(map->grid.IsBlocked(7, row)) << "unknown stays blocked for the planner";
  }
  v1::PlanRequest request;
  v1::PlanResponse response;
  StraightPlan(0.0, -0.5, 1.5, 0.5, &request, &response);
  const PlanPicture picture = DrawPlan(*map, info, ModelOf("first_order"), request, response);
  const image::Pixels pixels = picture.canvas.Render();
  for (int row : {0, 3}) {
    EXPECT_EQ(Key(CellPixel(pixels, picture.projection, map->grid, 0, row)),
              Key(kBlockedCellColor));
    EXPECT_EQ(Key(CellPixel(pixels, picture.projection, map->grid, 7, row)),
              Key(kUnknownCellColor));
  }
  EXPECT_NE(Key(kUnknownCellColor), Key(kBlockedCellColor));

  // The legend names unknown cells only when the map has them.
  // (A swatch: a run of 8 pixels of its colour; anti-aliased text never makes one.)
  const auto legend_has = [](bool unknown_cells, image::Rgb colour) {
    image::Canvas canvas(1600, 40);
    DrawLegend(10, 20, {.sampled = true, .unknown_cells = unknown_cells}, &canvas);
    const image::Pixels pixels = canvas.Render();
    int run = 0;
    for (int x = 0; x < pixels.width; ++x) {
      run = Key(pixels.at(x, 20)) == Key(colour) ? run + 1 : 0;
      if (run >= 8) return true;
    }
    return false;
  };
  EXPECT_TRUE(legend_has(true, kUnknownCellColor));
  EXPECT_FALSE(legend_has(false, kUnknownCellColor));
}

// README's floor plan (400 x 200 cells, drawn 800 px wide, with an unknown patch): the picture is
// wide enough for the legend with the occupied and unknown entries (drawn from x = 12).
TEST(DrawTest, TheLegendFitsThePictureOfANarrowMapWithUnknownCells) {
  const v1::MapInfo info = InfoOf("floor2", 400, 200, 0.05);
  absl::StatusOr<DrawnMap> map =
      LoadDrawnMap(std::string(LCPLAN_SOURCE_DIR) + "/examples/maps/floor2.yaml", info);
  ASSERT_TRUE(map.ok()) << map.status();
  ASSERT_GT(map->unknown_cells, 0u);
  v1::PlanRequest request;
  v1::PlanResponse response;
  StraightPlan(0.0, -0.5, 1.5, 0.5, &request, &response);
  const PlanPicture picture = DrawPlan(*map, info, ModelOf("first_order"), request, response);
  image::Canvas scratch(1600, 40);
  EXPECT_LE(DrawLegend(12, 20, {.sampled = true, .unknown_cells = true}, &scratch),
            picture.canvas.width() - 4);
}

TEST(DrawTest, MovingAiMapsHaveNoUnknownCells) {
  TempDir dir;
  absl::StatusOr<DrawnMap> map =
      LoadDrawnMap(WriteTopWallMap(dir.path(), 32, 16).string(), InfoOf("wall", 32, 16, 0.5));
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(map->unknown_cells, 0u);
}

TEST(DrawTest, MapFileOfAnotherSizeThanTheServersMapIsRefused) {
  TempDir dir;
  const fs::path file = WriteTopWallMap(dir.path(), 32, 16);
  absl::StatusOr<DrawnMap> map = LoadDrawnMap(file.string(), InfoOf("city", 256, 256, 0.1));
  ASSERT_FALSE(map.ok());
  EXPECT_THAT(map.status().message(), HasSubstr(file.string() + ": 32x16 cells"));
  EXPECT_THAT(map.status().message(), HasSubstr("\"city\" is 256x256"));
  EXPECT_THAT(map.status().message(), HasSubstr("not the file its bundle was made from"));
}

}  // namespace
}  // namespace lcplan::client
