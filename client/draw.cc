#include "client/draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "client/requests.h"
#include "lcplan/image/image.h"
#include "lcplan/map/grid_map.h"

namespace lcplan::client {
namespace {

namespace colors = image::colors;

// World metres -> pixel coordinates (y flipped: the image's row 0 is the map's top).
struct Projection {
  double px_per_m;
  int height_px;
  double X(double x_m) const { return x_m * px_per_m; }
  double Y(double y_m) const { return height_px - y_m * px_per_m; }
};

void DrawGrid(const map::GridMap& grid, int scale, image::Canvas* canvas) {
  image::Pixels cells{
      grid.width(), grid.height(),
      std::vector<image::Rgb>(static_cast<size_t>(grid.width()) * grid.height(), colors::kWhite)};
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < grid.width(); ++col) {
      if (grid.IsBlocked(col, row)) {
        cells.rgb[static_cast<size_t>(grid.height() - 1 - row) * grid.width() + col] = {60, 60, 60};
      }
    }
  }
  canvas->Raster(0, 0, cells, scale);
}

void DrawTrajectory(const v1::Trajectory& t, const Projection& p, double radius_m,
                    image::Canvas* canvas) {
  const int n = t.states_size();
  // A footprint about every robot diameter of travel.
  double since_m = 1e9;
  for (int i = 0; i < n; ++i) {
    const auto& s = t.states(i).values();
    if (s.size() < 2) continue;
    if (i > 0) {
      const auto& prev = t.states(i - 1).values();
      since_m += std::hypot(s[0] - prev[0], s[1] - prev[1]);
      canvas->Line(p.X(prev[0]), p.Y(prev[1]), p.X(s[0]), p.Y(s[1]), colors::kBlue,
                   std::max(1.5, p.px_per_m * 0.08));
    }
    if (since_m >= 2 * radius_m || i == n - 1) {
      canvas->Circle(p.X(s[0]), p.Y(s[1]), radius_m * p.px_per_m, colors::kCyan);
      since_m = 0;
    }
  }
}

}  // namespace

bool DrawPlanPng(const std::string& map_file, const v1::MapInfo& info,
                 const v1::PlanRequest& request, const v1::PlanResponse& response,
                 const std::string& png_path, std::string* error) {
  absl::StatusOr<map::GridMap> grid = map::LoadMovingAiMap(map_file, info.resolution_m());
  if (!grid.ok()) {
    *error = std::string(grid.status().message());
    return false;
  }
  const int scale = std::max(1, 1024 / std::max(grid->width(), grid->height()));
  image::Canvas canvas(grid->width() * scale, grid->height() * scale, colors::kWhite);
  DrawGrid(*grid, scale, &canvas);
  const Projection p{scale / info.resolution_m(), canvas.height()};
  const double radius_m = info.radius_m() > 0 ? info.radius_m() : 0.3;
  DrawTrajectory(response.trajectory(), p, radius_m, &canvas);

  const auto& start = request.start().values();
  if (start.size() >= 3) {
    const double x = p.X(start[0]), y = p.Y(start[1]);
    canvas.Disc(x, y, std::max(3.0, radius_m * p.px_per_m), colors::kGreen);
    const double len = std::max(8.0, 3 * radius_m * p.px_per_m);
    canvas.Arrow(x, y, x + len * std::cos(start[2]), y - len * std::sin(start[2]), colors::kGreen,
                 2.0);
  }
  const v1::Goal& g = request.goal();
  canvas.Circle(p.X(g.x_m()), p.Y(g.y_m()), std::max(3.0, g.tolerance_m() * p.px_per_m),
                colors::kRed, 2.0);
  canvas.Disc(p.X(g.x_m()), p.Y(g.y_m()), 2.5, colors::kRed);

  char caption[256];
  std::snprintf(caption, sizeof(caption), "%s %s %s: %s, cost %.1f s, %llu iterations",
                info.name().c_str(), request.model().c_str(), request.planner().c_str(),
                OutcomeShortName(response.outcome()).c_str(), response.statistics().cost_s(),
                static_cast<unsigned long long>(response.statistics().iterations()));
  const image::TextStyle style{.size_px = canvas.width() >= 800 ? 18.0 : 12.0};
  const image::TextSize size = canvas.MeasureText(caption, style);
  canvas.FillRect(0, 0, size.width_px + 10, size.height_px + 6, colors::kWhite, 0.85);
  canvas.Text(5, 3, caption, colors::kBlack, style);
  absl::Status written = canvas.WritePng(png_path);
  if (!written.ok()) {
    *error = std::string(written.message());
    return false;
  }
  return true;
}

}  // namespace lcplan::client
