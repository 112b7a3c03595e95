#include "client/draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "client/draw_scene.h"
#include "client/requests.h"
#include "lcplan/image/image.h"
#include "lcplan/map/grid_map.h"
#include "lcplan/mapfile/map_file.h"

namespace lcplan::client {
namespace {

namespace colors = image::colors;

constexpr image::Rgb kBuilding{60, 60, 60};
constexpr image::Rgb kPath{40, 90, 220};
constexpr image::Rgb kFootprint{0, 150, 190};
constexpr image::Rgb kSwitch{20, 20, 20};
constexpr image::Rgb kInk{20, 20, 20};
constexpr double kFooterPx = 72.0;
constexpr double kSceneLegendPx = 28.0;  // the extra legend line for obstacles and the patch
constexpr int kSnapshots = 6;            // about this many snapshot times with moving obstacles
constexpr double kFontPx = 14.0;

// The map to draw: a MovingAI .map at the bundle's resolution, a plain image at the bundle's
// resolution and origin, a ROS map as its YAML says.
absl::StatusOr<map::GridMap> LoadDrawnMap(const std::string& map_file, const v1::MapInfo& info) {
  absl::StatusOr<mapfile::MapFormat> format = mapfile::FormatOfPath(map_file);
  if (!format.ok()) return format.status();
  mapfile::LoadOptions options;
  if (*format != mapfile::MapFormat::kRosYaml) options.resolution_m = info.resolution_m();
  if (*format == mapfile::MapFormat::kPng || *format == mapfile::MapFormat::kPgm) {
    options.origin = map::MapOrigin{info.origin_x_m(), info.origin_y_m()};
  }
  absl::StatusOr<mapfile::LoadedMap> loaded = mapfile::LoadMapFile(map_file, options);
  if (!loaded.ok()) return loaded.status();
  return std::move(loaded->map);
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

void DrawGrid(const map::GridMap& grid, double scale, image::Canvas* canvas) {
  image::Pixels cells{
      grid.width(), grid.height(),
      std::vector<image::Rgb>(static_cast<size_t>(grid.width()) * grid.height(), colors::kWhite)};
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < grid.width(); ++col) {
      if (grid.IsBlocked(col, row)) {
        cells.rgb[static_cast<size_t>(grid.height() - 1 - row) * grid.width() + col] = kBuilding;
      }
    }
  }
  canvas->Raster(0, 0, cells, scale);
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
    canvas->Polyline(points, kPath, width_px);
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

// Legend entries in a row from (x, y): a sample of each mark, then its label.
void DrawLegend(double x, double y, bool sampled, bool by_speed, image::Canvas* canvas) {
  const image::TextStyle style{.size_px = kFontPx};
  const auto label = [&](const char* text) {
    canvas->Text(x, y - 8, text, kInk, style);
    x += canvas->MeasureText(text, style).width_px + 22;
  };
  canvas->Line(x, y, x + 26, y, by_speed ? image::Viridis(0.6) : kPath, 3.0);
  x += 32;
  label(sampled ? "path (samples)" : "path (straight between switches)");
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
}

void DrawCaption(const v1::MapInfo& info, const v1::PlanRequest& request,
                 const v1::PlanResponse& response, image::Canvas* canvas) {
  char caption[256];
  std::snprintf(caption, sizeof(caption), "%s %s %s: %s, cost %.1f s, %llu iterations",
                info.name().c_str(), request.model().c_str(), request.planner().c_str(),
                OutcomeShortName(response.outcome()).c_str(), response.statistics().cost_s(),
                static_cast<unsigned long long>(response.statistics().iterations()));
  const image::TextStyle style{.size_px = canvas->width() >= 800 ? 18.0 : 12.0};
  const image::TextSize size = canvas->MeasureText(caption, style);
  canvas->FillRect(0, 0, size.width_px + 10, size.height_px + 6, colors::kWhite, 0.85);
  canvas->Text(5, 3, caption, colors::kBlack, style);
}

}  // namespace

bool DrawPlanPng(const std::string& map_file, const v1::MapInfo& info, const v1::ModelInfo& model,
                 const v1::PlanRequest& request, const v1::PlanResponse& response,
                 const std::string& out_path, std::string* error) {
  absl::StatusOr<map::GridMap> grid = LoadDrawnMap(map_file, info);
  if (!grid.ok()) {
    *error = std::string(grid.status().message());
    return false;
  }
  const int scale = std::max(1, 1024 / std::max(grid->width(), grid->height()));
  const int map_w = grid->width() * scale, map_h = grid->height() * scale;
  const double footer_px = kFooterPx + (HasScene(request) ? kSceneLegendPx : 0.0);
  image::Canvas canvas(std::max(map_w, 900), map_h + static_cast<int>(footer_px), colors::kWhite);
  DrawGrid(*grid, scale, &canvas);
  const Projection p{scale / grid->resolution_m(), static_cast<double>(map_h), grid->origin()};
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
  const double footer_y = map_h + 18;
  // Footer: the scale bar and the colour bar, the legend under them.
  const double bar_end = DrawScaleBar(12, footer_y, p, grid->width_m(), &canvas);
  if (by_speed) DrawColourBar(bar_end + 40, footer_y - 4, model.wheel_speed_max_mps(), &canvas);
  DrawLegend(12, footer_y + 40, t.samples_size() > 0, by_speed, &canvas);
  DrawSceneLegend(12, footer_y + 40 + kSceneLegendPx, request, times, &canvas);
  absl::Status written = canvas.Write(out_path);
  if (!written.ok()) {
    *error = std::string(written.message());
    return false;
  }
  return true;
}

}  // namespace lcplan::client
