#include "render.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace lcplan::prep {
namespace {

using image::Canvas;
using image::Rgb;

constexpr Rgb kBlocked{70, 70, 78};
constexpr Rgb kTooNarrow{205, 205, 212};  // free, but the robot's centre cannot be there
constexpr Rgb kFree{255, 255, 255};
constexpr Rgb kMedial{20, 170, 60};
constexpr Rgb kRepulsive{215, 45, 45};
constexpr Rgb kAttractive{40, 90, 220};
constexpr Rgb kIntegrated{140, 50, 180};
constexpr Rgb kGoal{245, 140, 20};
constexpr Rgb kText{20, 20, 20};
constexpr int kTitlePx = 30;
constexpr int kLegendPx = 44;
constexpr int kGapPx = 8;

enum class Field { kRepulsive, kAttractive, kIntegrated };

struct View {
  double x0, y0, x1, y1;  // world rectangle
  double px_per_m;
  int w, h;
  double PxX(double x) const { return (x - x0) * px_per_m; }
  double PxY(double y) const { return (y1 - y) * px_per_m; }  // y up in the world, down in PNG
  double WorldX(double px) const { return x0 + px / px_per_m; }
  double WorldY(double py) const { return y1 - py / px_per_m; }
};

void DrawMap(const bundle::Bundle& b, const View& v, int ox, int oy, Canvas* c) {
  const map::GridMap& m = b.map();
  image::Pixels cells{v.w, v.h, std::vector<Rgb>(static_cast<size_t>(v.w) * v.h, kBlocked)};
  for (int py = 0; py < v.h; ++py) {
    for (int px = 0; px < v.w; ++px) {
      int col = 0, row = 0;
      if (m.WorldToCell(v.WorldX(px + 0.5), v.WorldY(py + 0.5), &col, &row) &&
          !m.IsBlocked(col, row)) {
        cells.rgb[static_cast<size_t>(py) * v.w + px] =
            b.distance_field().clearance_m(col, row) >= b.radius_m() ? kFree : kTooNarrow;
      }
    }
  }
  c->Raster(ox, oy, cells, 1.0);
}

void DrawMedialAxis(const bundle::Bundle& b, const View& v, int ox, int oy, Canvas* c) {
  const auto& nodes = b.medial_axis().nodes();
  const double thick = std::clamp(v.px_per_m * b.resolution_m(), 1.5, 3.0);
  auto inside = [&](const medial::MedialNode& n) {
    return n.x_m >= v.x0 && n.x_m <= v.x1 && n.y_m >= v.y0 && n.y_m <= v.y1;
  };
  for (const medial::MedialEdge& e : b.medial_axis().edges()) {
    const medial::MedialNode& a = nodes[e.from];
    const medial::MedialNode& n = nodes[e.to];
    if (!inside(a) || !inside(n)) continue;  // edges are one cell long: clip by their ends
    // Round ends, so the one-cell edges join into a smooth line.
    c->Polyline({{ox + v.PxX(a.x_m), oy + v.PxY(a.y_m)}, {ox + v.PxX(n.x_m), oy + v.PxY(n.y_m)}},
                kMedial, thick);
  }
}

void DrawArrows(const bundle::Bundle& b, const medial::AttractiveField* goal, Field field,
                const View& v, int spacing, int ox, int oy, Canvas* c) {
  const double len = spacing * 0.8;
  const Rgb color = field == Field::kRepulsive    ? kRepulsive
                    : field == Field::kAttractive ? kAttractive
                                                  : kIntegrated;
  for (int py = spacing / 2; py < v.h; py += spacing) {
    for (int px = spacing / 2; px < v.w; px += spacing) {
      const double x = v.WorldX(px), y = v.WorldY(py);
      int col = 0, row = 0;
      if (!b.map().WorldToCell(x, y, &col, &row) ||
          b.distance_field().clearance_m(col, row) < b.radius_m()) {
        continue;
      }
      medial::Vec2 u = field == Field::kRepulsive ? b.fields().Repulsive(x, y)
                       : field == Field::kAttractive
                           ? goal->Attractive(x, y)
                           : goal->Integrated(x, y, b.fields().options().w);
      if (u.x == 0.0 && u.y == 0.0) continue;
      const double sx = ox + px - 0.5 * len * u.x, sy = oy + py + 0.5 * len * u.y;
      c->Arrow(sx, sy, sx + len * u.x, sy - len * u.y, color, 1.4, std::max(5.0, len * 0.45));
    }
  }
}

void DrawScaleBar(const View& v, int ox, int oy, Canvas* c) {
  // A round length near a fifth of the panel width.
  const double target_m = (v.x1 - v.x0) / 5.0;
  const double p10 = std::pow(10.0, std::floor(std::log10(target_m)));
  double len_m = p10;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    if (f * p10 <= target_m) len_m = f * p10;
  }
  const double len_px = len_m * v.px_per_m;
  const std::string label = absl::StrFormat("%g m", len_m);
  const image::TextStyle style{.size_px = 13};
  const image::TextSize text = c->MeasureText(label, style);
  const double x = ox + 10, y = oy + v.h - 14;
  c->FillRect(x - 5, y - 12, len_px + 16 + text.width_px, 22, kFree, 0.85);
  c->FillRect(x, y, len_px, 3, kText);
  c->FillRect(x, y - 4, 2, 7, kText);
  c->FillRect(x + len_px - 2, y - 4, 2, 7, kText);
  c->Text(x + len_px + 6, y + 1.5 - text.height_px / 2, label, kText, style);
}

}  // namespace

const char kRenderLegend[] =
    "Colours: dark grey = building (blocked cell); white = free space the robot's centre may\n"
    "occupy (clearance >= robot radius); light grey = free cells too close to a building for\n"
    "the robot's centre; green lines = medial axis graph; red arrows = repulsive field U_rep\n"
    "(away from the nearest building); blue arrows = attractive field U_att towards the goal\n"
    "(along the medial axis); purple arrows = integrated field U_int = w U_rep + (1 - w) U_att;\n"
    "orange disc = goal. Arrows sit on a coarse lattice, one per lattice point in the robot's\n"
    "free space; a scale bar is at the bottom left of each panel.";

absl::StatusOr<Canvas> RenderBundle(const bundle::Bundle& b, const RenderOptions& o) {
  const map::GridMap& m = b.map();
  const map::GridFrame& f = m.frame();
  View v{f.min_x_m(), f.min_y_m(), f.max_x_m(), f.max_y_m(), 1.0, 0, 0};
  if (o.region) {
    const auto& r = *o.region;
    v.x0 = std::max(f.min_x_m(), std::min(r[0], r[2]));
    v.x1 = std::min(f.max_x_m(), std::max(r[0], r[2]));
    v.y0 = std::max(f.min_y_m(), std::min(r[1], r[3]));
    v.y1 = std::min(f.max_y_m(), std::max(r[1], r[3]));
    if (!(v.x1 - v.x0 > 0.0 && v.y1 - v.y0 > 0.0)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "--region %g,%g,%g,%g does not overlap the map (x %g..%g m, y %g..%g m)", r[0], r[1],
          r[2], r[3], f.min_x_m(), f.max_x_m(), f.min_y_m(), f.max_y_m()));
    }
  }
  const int panel = std::clamp(o.panel_px, 100, 4000);
  v.px_per_m = panel / std::max(v.x1 - v.x0, v.y1 - v.y0);
  v.w = static_cast<int>(std::lround((v.x1 - v.x0) * v.px_per_m));
  v.h = static_cast<int>(std::lround((v.y1 - v.y0) * v.px_per_m));

  std::shared_ptr<const medial::AttractiveField> goal;
  if (o.goal) {
    absl::StatusOr<std::shared_ptr<const medial::AttractiveField>> g =
        b.fields().ForGoal((*o.goal)[0], (*o.goal)[1]);
    if (!g.ok()) return g.status();
    goal = *g;
  }
  std::vector<std::pair<Field, std::string>> panels = {
      {Field::kRepulsive, "Medial axis (green) + U_rep (red)"}};
  if (goal) {
    panels.push_back({Field::kAttractive, "U_att (blue) to the goal"});
    panels.push_back(
        {Field::kIntegrated, absl::StrFormat("U_int (purple), w = %.2f", b.fields().options().w)});
  }
  const int n = static_cast<int>(panels.size());
  Canvas canvas(n * v.w + (n + 1) * kGapPx, v.h + kTitlePx + kLegendPx + kGapPx,
                image::colors::kWhite);
  const int spacing = std::max(6, o.arrow_spacing_px);
  for (int i = 0; i < n; ++i) {
    const int ox = kGapPx + i * (v.w + kGapPx), oy = kTitlePx;
    canvas.Text(ox, 5, panels[i].second, kText, {.size_px = 17, .bold = true});
    DrawMap(b, v, ox, oy, &canvas);
    DrawMedialAxis(b, v, ox, oy, &canvas);
    DrawArrows(b, goal.get(), panels[i].first, v, spacing, ox, oy, &canvas);
    if (goal && goal->goal_x_m() >= v.x0 && goal->goal_x_m() <= v.x1 && goal->goal_y_m() >= v.y0 &&
        goal->goal_y_m() <= v.y1) {
      const double gx = ox + v.PxX(goal->goal_x_m()), gy = oy + v.PxY(goal->goal_y_m());
      canvas.Disc(gx, gy, 7, kGoal);
      canvas.Circle(gx, gy, 9, kText, 1.5);
    }
    DrawScaleBar(v, ox, oy, &canvas);
    canvas.StrokeRect(ox - 1, oy - 1, v.w + 2, v.h + 2, kText);
  }
  const std::string caption = absl::StrFormat(
      "%s  %dx%d cells at %g m, robot radius %g m, region x %.1f-%.1f y %.1f-%.1f m%s", b.name(),
      m.width(), m.height(), m.resolution_m(), b.radius_m(), v.x0, v.x1, v.y0, v.y1,
      goal ? absl::StrFormat(", goal (%.1f, %.1f)", goal->goal_x_m(), goal->goal_y_m()) : "");
  canvas.Text(kGapPx, kTitlePx + v.h + 6, caption, kText, {.size_px = 13});
  canvas.Text(kGapPx, kTitlePx + v.h + 24,
              "dark grey: building   light grey: too narrow for the robot   white: free", kText,
              {.size_px = 13});
  return canvas;
}

}  // namespace lcplan::prep
