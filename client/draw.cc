#include "client/draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/draw_scene.h"
#include "client/requests.h"
#include "lcplan/image/image.h"
#include "lcplan/map/grid_map.h"
#include "lcplan/mapfile/map_file.h"

namespace lcplan::client {
namespace {

namespace colors = image::colors;

constexpr image::Rgb kFootprint{0, 150, 190};
constexpr image::Rgb kSwitch{20, 20, 20};
constexpr image::Rgb kInk{20, 20, 20};
constexpr double kHeaderPx = 30.0;  // the caption's line above the map
constexpr double kFooterPx = 72.0;
// The narrowest picture: what the legend's one line needs (with the occupied / unknown entries).
constexpr int kMinWidthPx = 900;
constexpr int kMinWidthWithUnknownPx = 1000;
constexpr double kSceneLegendPx = 28.0;  // the extra legend line for obstacles and the patch
constexpr int kSnapshots = 6;            // about this many snapshot times with moving obstacles
constexpr double kFontPx = 14.0;

// The bytes of `path` ("" when it cannot be read).
std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The cells of a trinary-mode image that its rule calls neither free nor occupied: blocked
// under `rule`, free under a rule that only refuses what `rule` calls occupied (p >
// occupied_thresh). BlockedCells decides both, so this agrees with the planner's map by
// construction. Row 0 at the bottom.
absl::StatusOr<std::vector<uint8_t>> UnknownCells(const mapfile::RasterImage& image,
                                                  const mapfile::OccupancyRule& rule) {
  absl::StatusOr<std::vector<uint8_t>> blocked = mapfile::BlockedCells(image, rule);
  if (!blocked.ok()) return blocked.status();
  if (rule.occupied_thresh >= 1.0) return blocked;  // nothing is occupied: every blocked cell
  mapfile::OccupancyRule occupied_only = rule;
  occupied_only.free_thresh = std::nextafter(rule.occupied_thresh, 2.0);  // p <= occupied_thresh
  occupied_only.occupied_thresh = 1.0;
  absl::StatusOr<std::vector<uint8_t>> occupied = mapfile::BlockedCells(image, occupied_only);
  if (!occupied.ok()) return occupied.status();
  for (size_t i = 0; i < blocked->size(); ++i) (*blocked)[i] = (*blocked)[i] && !(*occupied)[i];
  return blocked;
}

// The unknown cells of a loaded ROS map or plain image (in trinary mode), from the bytes it was
// read from; none for MovingAI maps and other modes.
absl::StatusOr<std::vector<uint8_t>> UnknownCellsOf(const mapfile::LoadedMap& loaded) {
  mapfile::OccupancyRule rule;  // a plain image: map_server's defaults
  std::string_view image_bytes = loaded.bytes;
  std::string image_source = loaded.files.empty() ? "" : loaded.files.back();
  if (loaded.format == mapfile::MapFormat::kMovingAi) return std::vector<uint8_t>{};
  if (loaded.format == mapfile::MapFormat::kRosYaml) {
    // bytes: the YAML's, then its image's.
    const std::string yaml = ReadBytes(loaded.files.front());
    if (loaded.files.size() != 2 || loaded.bytes.compare(0, yaml.size(), yaml) != 0) {
      return absl::FailedPreconditionError(
          absl::StrCat(loaded.files.front(), ": changed while it was read"));
    }
    absl::StatusOr<mapfile::RosMapYaml> parsed =
        mapfile::ParseRosMapYaml(yaml, loaded.files.front());
    if (!parsed.ok()) return parsed.status();
    rule = parsed->rule;
    image_bytes.remove_prefix(yaml.size());
  }
  if (rule.mode != mapfile::OccupancyMode::kTrinary) return std::vector<uint8_t>{};
  absl::StatusOr<mapfile::RasterImage> image = mapfile::DecodeImage(image_bytes, image_source);
  if (!image.ok()) return image.status();
  return UnknownCells(*image, rule);
}

// The samples when the answer has them (the true path), else the control-switch states, each
// with its time on the request's clock.
std::vector<PathPoint> PathOf(const v1::Trajectory& t) {
  std::vector<PathPoint> path;
  const auto add = [&path](double time_s, const v1::State& s) {
    const auto& v = s.values();
    if (v.size() < 3) return;
    path.push_back({time_s, v[0], v[1], v[2], v.size() >= 5 ? 0.5 * (v[3] + v[4]) : 0.0});
  };
  if (t.samples_size() > 0) {
    for (const v1::TimedState& s : t.samples()) add(s.time_s(), s.state());
  } else {
    double time_s = 0.0;
    for (int i = 0; i < t.states_size(); ++i) {
      add(time_s, t.states(i));
      if (i < t.durations_s_size()) time_s += t.durations_s(i);
    }
  }
  return path;
}

void DrawGrid(const DrawnMap& map, double scale, double top_px, image::Canvas* canvas) {
  const map::GridMap& grid = map.grid;
  image::Pixels cells{
      grid.width(), grid.height(),
      std::vector<image::Rgb>(static_cast<size_t>(grid.width()) * grid.height(), colors::kWhite)};
  const bool with_unknown = map.unknown.size() == grid.cell_count();
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < grid.width(); ++col) {
      if (!grid.IsBlocked(col, row)) continue;
      const bool unknown = with_unknown && map.unknown[grid.Index(col, row)] != 0;
      cells.rgb[static_cast<size_t>(grid.height() - 1 - row) * grid.width() + col] =
          unknown ? kUnknownCellColor : kBlockedCellColor;
    }
  }
  canvas->Raster(0, top_px, cells, scale);
}

// The footprint disc every `spacing_m` of travel along the path, and at its end.
void DrawFootprints(const std::vector<PathPoint>& path, const Projection& p, double radius_m,
                    double spacing_m, image::Canvas* canvas) {
  double since_m = spacing_m;
  for (size_t i = 0; i < path.size(); ++i) {
    if (i > 0) since_m += std::hypot(path[i].x_m - path[i - 1].x_m, path[i].y_m - path[i - 1].y_m);
    if (since_m >= spacing_m || i + 1 == path.size()) {
      canvas->Disc(p.X(path[i].x_m), p.Y(path[i].y_m), radius_m * p.px_per_m, kFootprint, 0.12);
      canvas->Circle(p.X(path[i].x_m), p.Y(path[i].y_m), radius_m * p.px_per_m, kFootprint, 1.2);
      since_m = 0.0;
    }
  }
}

// The path: one colour, or coloured by speed (0..max_speed_mps) when by_speed.
void DrawPath(const std::vector<PathPoint>& path, const Projection& p, bool by_speed,
              double max_speed_mps, double width_px, image::Canvas* canvas) {
  if (!by_speed) {
    std::vector<image::Point> points;
    for (const PathPoint& q : path) points.push_back({p.X(q.x_m), p.Y(q.y_m)});
    canvas->Polyline(points, kPathColor, width_px);
    return;
  }
  for (size_t i = 1; i < path.size(); ++i) {
    const double v = 0.5 * (std::abs(path[i - 1].speed_mps) + std::abs(path[i].speed_mps));
    canvas->Polyline(
        {{p.X(path[i - 1].x_m), p.Y(path[i - 1].y_m)}, {p.X(path[i].x_m), p.Y(path[i].y_m)}},
        image::Viridis(v / max_speed_mps), width_px);
  }
}

// A disc with an arrow along heading theta_rad (when given).
void DrawPose(double x_px, double y_px, const double* theta_rad, double radius_px, double len_px,
              image::Rgb color, image::Canvas* canvas) {
  canvas->Disc(x_px, y_px, radius_px, color);
  if (theta_rad == nullptr) return;
  canvas->Arrow(x_px, y_px, x_px + len_px * std::cos(*theta_rad),
                y_px - len_px * std::sin(*theta_rad), color, 2.5, std::max(8.0, len_px * 0.35));
}

// A round length near a sixth of the map's width, drawn at (x, y) (its left end, bar top);
// returns its right end.
double DrawScaleBar(double x, double y, const Projection& p, double width_m,
                    image::Canvas* canvas) {
  const double target_m = width_m / 6.0;
  const double p10 = std::pow(10.0, std::floor(std::log10(target_m)));
  double len_m = p10;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    if (f * p10 <= target_m) len_m = f * p10;
  }
  const double len_px = len_m * p.px_per_m;
  canvas->FillRect(x, y, len_px, 4, kInk);
  canvas->FillRect(x, y - 4, 2, 12, kInk);
  canvas->FillRect(x + len_px - 2, y - 4, 2, 12, kInk);
  char label[32];
  std::snprintf(label, sizeof(label), "%g m", len_m);
  canvas->Text(x + len_px / 2, y + 8, label, kInk,
               {.size_px = kFontPx, .align = image::Align::kCenter});
  return x + len_px;
}

// A horizontal viridis bar from 0 to max_speed_mps with its end labels.
void DrawColourBar(double x, double y, double max_speed_mps, image::Canvas* canvas) {
  const double w = 160, h = 12;
  canvas->Text(x, y - 2, "speed", kInk, {.size_px = kFontPx});
  x += canvas->MeasureText("speed ", {.size_px = kFontPx}).width_px;
  for (int i = 0; i < 64; ++i) {
    canvas->FillRect(x + w * i / 64, y, w / 64 + 0.5, h, image::Viridis((i + 0.5) / 64));
  }
  canvas->StrokeRect(x, y, w, h, kInk);
  const image::TextStyle small{.size_px = 12, .align = image::Align::kCenter};
  char label[32];
  std::snprintf(label, sizeof(label), "%.2g m/s", max_speed_mps);
  canvas->Text(x, y + h + 2, "0", kInk, small);
  canvas->Text(x + w, y + h + 2, label, kInk, small);
}

// The caption on the header line above the map (nothing of it covers the map).
void DrawCaption(const v1::MapInfo& info, const v1::PlanRequest& request,
                 const v1::PlanResponse& response, image::Canvas* canvas) {
  char caption[256];
  std::snprintf(caption, sizeof(caption), "%s %s %s: %s, cost %.1f s, %llu iterations",
                info.name().c_str(), request.model().c_str(), request.planner().c_str(),
                OutcomeShortName(response.outcome()).c_str(), response.statistics().cost_s(),
                static_cast<unsigned long long>(response.statistics().iterations()));
  const image::TextStyle style{.size_px = 18.0};
  const image::TextSize size = canvas->MeasureText(caption, style);
  canvas->Text(6, std::max(0.0, (kHeaderPx - size.height_px) / 2), caption, colors::kBlack, style);
}

}  // namespace

absl::StatusOr<DrawnMap> LoadDrawnMap(const std::string& map_file, const v1::MapInfo& info) {
  absl::StatusOr<mapfile::MapFormat> format = mapfile::FormatOfPath(map_file);
  if (!format.ok()) return format.status();
  mapfile::LoadOptions options;
  if (*format != mapfile::MapFormat::kRosYaml) options.resolution_m = info.resolution_m();
  if (*format == mapfile::MapFormat::kPng || *format == mapfile::MapFormat::kPgm) {
    options.origin = map::MapOrigin{info.origin_x_m(), info.origin_y_m()};
  }
  absl::StatusOr<mapfile::LoadedMap> loaded = mapfile::LoadMapFile(map_file, options);
  if (!loaded.ok()) return loaded.status();
  const map::GridMap& grid = loaded->map;
  if (info.width_cells() > 0 && (static_cast<uint32_t>(grid.width()) != info.width_cells() ||
                                 static_cast<uint32_t>(grid.height()) != info.height_cells())) {
    return absl::InvalidArgumentError(
        absl::StrCat(map_file, ": ", grid.width(), "x", grid.height(),
                     " cells, but the server's map \"", info.name(), "\" is ", info.width_cells(),
                     "x", info.height_cells(), ": not the file its bundle was made from"));
  }
  absl::StatusOr<std::vector<uint8_t>> unknown = UnknownCellsOf(*loaded);
  if (!unknown.ok()) return unknown.status();
  DrawnMap out{std::move(loaded->map), *std::move(unknown), 0};
  out.unknown_cells = static_cast<size_t>(std::count(out.unknown.begin(), out.unknown.end(), 1));
  if (out.unknown_cells == 0) out.unknown.clear();
  return out;
}

double DrawLegend(double x, double y, const LegendOptions& options, image::Canvas* canvas) {
  const image::TextStyle style{.size_px = kFontPx};
  const auto label = [&](const char* text) {
    canvas->Text(x, y - 8, text, kInk, style);
    x += canvas->MeasureText(text, style).width_px + 22;
  };
  if (options.by_speed) {
    constexpr int kSteps = 12;  // the ramp from slow (dark blue) to fast (yellow)
    for (int i = 0; i < kSteps; ++i) {
      canvas->FillRect(x + kLegendPathSamplePx * i / kSteps, y - 1.5,
                       kLegendPathSamplePx / kSteps + 0.5, 3.0, image::Viridis((i + 0.5) / kSteps));
    }
  } else {
    canvas->Line(x, y, x + kLegendPathSamplePx, y, kPathColor, 3.0);
  }
  x += kLegendPathSamplePx + 6;
  if (options.by_speed) {
    label(options.sampled ? "path by speed (samples)"
                          : "path by speed (straight between switches)");
  } else {
    label(options.sampled ? "path (samples)" : "path (straight between switches)");
  }
  canvas->Circle(x + 8, y, 8, kFootprint, 1.2);
  x += 22;
  label("footprint");
  canvas->Disc(x + 3, y, 3, kSwitch);
  x += 12;
  label("control switch");
  canvas->Disc(x + 6, y, 6, colors::kGreen);
  x += 18;
  label("start");
  canvas->Circle(x + 7, y, 7, colors::kRed, 2.0);
  x += 20;
  label("goal");
  if (options.unknown_cells) {  // otherwise dark grey is plainly the buildings
    canvas->FillRect(x, y - 7, 14, 14, kBlockedCellColor);
    x += 20;
    label("occupied");
    canvas->FillRect(x, y - 7, 14, 14, kUnknownCellColor);
    x += 20;
    label("unknown (planned as blocked)");
  }
  return x - 22;  // after the last label (label() moved on by its width and a gap)
}

PlanPicture DrawPlan(const DrawnMap& map, const v1::MapInfo& info, const v1::ModelInfo& model,
                     const v1::PlanRequest& request, const v1::PlanResponse& response) {
  const map::GridMap& grid = map.grid;
  const int scale = std::max(1, 1024 / std::max(grid.width(), grid.height()));
  const int map_w = grid.width() * scale, map_h = grid.height() * scale;
  const double footer_px = kFooterPx + (HasScene(request) ? kSceneLegendPx : 0.0);
  PlanPicture picture{
      image::Canvas(std::max(map_w, map.unknown_cells > 0 ? kMinWidthWithUnknownPx : kMinWidthPx),
                    static_cast<int>(kHeaderPx) + map_h + static_cast<int>(footer_px),
                    colors::kWhite),
      Projection{scale / grid.resolution_m(), static_cast<double>(map_h), grid.origin(),
                 kHeaderPx}};
  image::Canvas& canvas = picture.canvas;
  const Projection& p = picture.projection;
  DrawGrid(map, scale, kHeaderPx, &canvas);
  const double radius_m = info.radius_m() > 0 ? info.radius_m() : 0.3;
  if (request.has_occupancy()) DrawPatch(request.occupancy(), p, &canvas);
  DrawStaticObstacles(request, p, &canvas);

  const v1::Trajectory& t = response.trajectory();
  const std::vector<PathPoint> path = PathOf(t);
  const double end_s = path.empty() ? 0.0 : path.back().time_s;
  const bool moving = HasMovingObstacles(request);
  // Moving obstacles: their tracks over the trajectory's time (10 s without one).
  const double track_end_s = end_s > 0 ? end_s : 10.0;
  if (moving) DrawTracks(request, track_end_s, p, &canvas);
  const bool by_speed = model.system() == "second_order" && model.wheel_speed_max_mps() > 0;
  double length_m = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    length_m += std::hypot(path[i].x_m - path[i - 1].x_m, path[i].y_m - path[i - 1].y_m);
  }
  // With moving obstacles the footprints are the snapshots' (at the obstacles' times).
  if (!moving) DrawFootprints(path, p, radius_m, std::max(2 * radius_m, length_m / 40), &canvas);
  DrawPath(path, p, by_speed, model.wheel_speed_max_mps(), std::max(3.0, p.px_per_m * 0.12),
           &canvas);
  const std::vector<double> times =
      moving ? SnapshotTimesWithEncounters(request, path, track_end_s, kSnapshots)
             : std::vector<double>{};
  DrawSnapshots(request, path, times, radius_m, p, &canvas);
  for (const v1::State& s : t.states()) {
    if (s.values_size() >= 2) canvas.Disc(p.X(s.values(0)), p.Y(s.values(1)), 3, kSwitch);
  }

  const double pose_px = std::max(5.0, radius_m * p.px_per_m);
  const auto& start = request.start().values();
  if (start.size() >= 3) {
    DrawPose(p.X(start[0]), p.Y(start[1]), &start[2], pose_px, std::max(32.0, 5 * pose_px),
             colors::kGreen, &canvas);
  }
  const v1::Goal& g = request.goal();
  const double goal_theta = g.theta_rad();
  canvas.Circle(p.X(g.x_m()), p.Y(g.y_m()), std::max(4.0, g.tolerance_m() * p.px_per_m),
                colors::kRed, 2.5);
  DrawPose(p.X(g.x_m()), p.Y(g.y_m()), g.has_theta_rad() ? &goal_theta : nullptr, 3.0,
           std::max(32.0, 5 * pose_px), colors::kRed, &canvas);

  DrawCaption(info, request, response, &canvas);
  const double footer_y = kHeaderPx + map_h + 18;
  // Footer: the scale bar and the colour bar, the legend under them.
  const double bar_end = DrawScaleBar(12, footer_y, p, grid.width_m(), &canvas);
  if (by_speed) DrawColourBar(bar_end + 40, footer_y - 4, model.wheel_speed_max_mps(), &canvas);
  DrawLegend(12, footer_y + 40,
             {.sampled = t.samples_size() > 0,
              .by_speed = by_speed,
              .unknown_cells = map.unknown_cells > 0},
             &canvas);
  DrawSceneLegend(12, footer_y + 40 + kSceneLegendPx, request, times, &canvas);
  return picture;
}

bool WritePlanPicture(const DrawnMap& map, const v1::MapInfo& info, const v1::ModelInfo& model,
                      const v1::PlanRequest& request, const v1::PlanResponse& response,
                      const std::string& out_path, std::string* error) {
  const PlanPicture picture = DrawPlan(map, info, model, request, response);
  absl::Status written = picture.canvas.Write(out_path);
  if (!written.ok()) {
    *error = std::string(written.message());
    return false;
  }
  return true;
}

}  // namespace lcplan::client
