#include "plot.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace lcplan::train {
namespace {

constexpr double kTickPx = 5.0;
constexpr double kTickFontPx = 12.0;
constexpr double kLabelFontPx = 14.0;
constexpr double kTitleFontPx = 17.0;
constexpr image::Rgb kInk{25, 25, 25};
constexpr image::Rgb kGridLine{232, 232, 232};

std::string TickLabel(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0.0;  // no "-0" or "1e-17" labels
  return absl::StrFormat("%.4g", v);
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(hi - lo) || target < 1) return {};
  const double raw = (hi - lo) / target;
  const double p10 = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * p10;
  for (double f : {1.0, 2.0, 5.0}) {
    if (f * p10 >= raw) {
      step = f * p10;
      break;
    }
  }
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9 && ticks.size() < 50;
       k += 1.0) {
    ticks.push_back(k * step);
  }
  return ticks;
}

Axes::Axes(image::Canvas* canvas, int left, int top, int width, int height, double x0, double x1,
           double y0, double y1)
    : canvas_(canvas),
      left_(left),
      top_(top),
      width_(width),
      height_(height),
      x0_(x0),
      x1_(x1),
      y0_(y0),
      y1_(y1) {}

double Axes::Px(double x) const { return left_ + (x - x0_) / (x1_ - x0_) * width_; }
double Axes::Py(double y) const { return top_ + height_ - (y - y0_) / (y1_ - y0_) * height_; }

void Axes::Frame(const std::string& title, const std::string& x_label, const std::string& y_label) {
  const image::TextStyle tick{.size_px = kTickFontPx, .align = image::Align::kCenter};
  const image::TextStyle right{.size_px = kTickFontPx, .align = image::Align::kRight};
  const double tick_h = canvas_->MeasureText("0", tick).height_px;
  const std::vector<double> xs = NiceTicks(x0_, x1_), ys = NiceTicks(y0_, y1_);
  const double x_step = xs.size() > 1 ? xs[1] - xs[0] : 1.0;
  const double y_step = ys.size() > 1 ? ys[1] - ys[0] : 1.0;
  const double bottom = top_ + height_;
  for (double x : xs) {
    canvas_->Line(Px(x), bottom, Px(x), bottom + kTickPx, kInk);
    canvas_->Text(Px(x), bottom + kTickPx + 1, TickLabel(x, x_step), kInk, tick);
  }
  double widest = 0.0;
  for (double y : ys) {
    const std::string label = TickLabel(y, y_step);
    widest = std::max(widest, canvas_->MeasureText(label, right).width_px);
    canvas_->Line(left_ - kTickPx, Py(y), left_, Py(y), kInk);
    canvas_->Text(left_ - kTickPx - 2, Py(y) - tick_h / 2, label, kInk, right);
  }
  canvas_->StrokeRect(left_, top_, width_, height_, kInk);
  canvas_->Text(left_, top_ - kTitleFontPx * 1.6, title, kInk,
                {.size_px = kTitleFontPx, .bold = true});
  canvas_->Text(left_ + width_ / 2.0, bottom + kTickPx + tick_h + 3, x_label, kInk,
                {.size_px = kLabelFontPx, .align = image::Align::kCenter});
  canvas_->Text(left_ - kTickPx - widest - 8 - kLabelFontPx * 1.2, top_ + height_ / 2.0, y_label,
                kInk, {.size_px = kLabelFontPx, .align = image::Align::kCenter, .vertical = true});
}

void Axes::Point(double x, double y, image::Rgb color, double radius_px) {
  canvas_->Disc(Px(x), Py(y), radius_px, color);
}

void Axes::Segment(double xa, double ya, double xb, double yb, image::Rgb color, double thickness) {
  canvas_->Line(Px(xa), Py(ya), Px(xb), Py(yb), color, thickness);
}

void Axes::Polyline(const std::vector<double>& xs, const std::vector<double>& ys, image::Rgb color,
                    double thickness) {
  std::vector<image::Point> points;
  for (size_t i = 0; i < std::min(xs.size(), ys.size()); ++i)
    points.push_back({Px(xs[i]), Py(ys[i])});
  canvas_->Polyline(points, color, thickness);
}

void Axes::HeatMap(const std::vector<double>& counts, int bins_x, int bins_y, image::Rgb hot) {
  if (bins_x <= 0 || bins_y <= 0 || counts.size() != static_cast<size_t>(bins_x) * bins_y) return;
  double top = 0.0;
  for (double c : counts) top = std::max(top, c);
  if (top <= 0.0) return;
  // Square-root scale so sparse bins stay visible.
  const double cell_x = static_cast<double>(width_) / bins_x;
  const double cell_y = static_cast<double>(height_) / bins_y;
  for (int ix = 0; ix < bins_x; ++ix) {
    for (int iy = 0; iy < bins_y; ++iy) {
      const double c = counts[static_cast<size_t>(ix) * bins_y + iy];
      canvas_->FillRect(left_ + ix * cell_x, top_ + (bins_y - 1 - iy) * cell_y, cell_x, cell_y,
                        image::Mix(image::colors::kWhite, hot, std::sqrt(c / top)));
    }
  }
}

void Legend(image::Canvas* canvas, double left, double top,
            const std::vector<std::pair<image::Rgb, std::string>>& entries) {
  const image::TextStyle style{.size_px = kLabelFontPx};
  double x = left;
  for (const auto& [color, label] : entries) {
    const double h = canvas->MeasureText(label, style).height_px;
    canvas->Line(x, top + h / 2, x + 24, top + h / 2, color, 3.0);
    canvas->Text(x + 30, top, label, kInk, style);
    x += 30 + canvas->MeasureText(label, style).width_px + 24;
  }
}

}  // namespace lcplan::train
