#include "plot.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace lcplan::train {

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
  canvas_->DrawRect(left_, top_, width_, height_, image::colors::kBlack);
  canvas_->DrawText(left_, top_ - 2 * image::kGlyphHeightPx - 2, title, image::colors::kBlack, 2);
  const auto num = [](double v) { return absl::StrFormat("%.3g", v); };
  canvas_->DrawText(left_, top_ + height_ + 4, num(x0_), image::colors::kBlack);
  const std::string x1 = num(x1_);
  canvas_->DrawText(left_ + width_ - image::Canvas::TextWidth(x1), top_ + height_ + 4, x1,
                    image::colors::kBlack);
  canvas_->DrawText(left_ + width_ / 2 - image::Canvas::TextWidth(x_label) / 2, top_ + height_ + 4,
                    x_label, image::colors::kBlack);
  const std::string y0 = num(y0_), y1 = num(y1_);
  canvas_->DrawText(left_ - image::Canvas::TextWidth(y0) - 3,
                    top_ + height_ - image::kGlyphHeightPx, y0, image::colors::kBlack);
  canvas_->DrawText(left_ - image::Canvas::TextWidth(y1) - 3, top_, y1, image::colors::kBlack);
  canvas_->DrawText(left_ - image::Canvas::TextWidth(y_label) - 3, top_ + height_ / 2, y_label,
                    image::colors::kBlack);
}

void Axes::Point(double x, double y, image::Rgb color, double radius_px) {
  canvas_->Disc(Px(x), Py(y), radius_px, color);
}

void Axes::Segment(double xa, double ya, double xb, double yb, image::Rgb color, double thickness) {
  canvas_->Line(Px(xa), Py(ya), Px(xb), Py(yb), color, thickness);
}

void Axes::Polyline(const std::vector<double>& xs, const std::vector<double>& ys, image::Rgb color,
                    double thickness) {
  for (size_t i = 1; i < std::min(xs.size(), ys.size()); ++i) {
    Segment(xs[i - 1], ys[i - 1], xs[i], ys[i], color, thickness);
  }
}

void Axes::HeatMap(const std::vector<double>& counts, int bins_x, int bins_y, image::Rgb hot) {
  double top = 0.0;
  for (double c : counts) top = std::max(top, c);
  if (top <= 0.0) return;
  for (int ix = 0; ix < bins_x; ++ix) {
    for (int iy = 0; iy < bins_y; ++iy) {
      const double c = counts[static_cast<size_t>(ix) * bins_y + iy];
      const double xa = x0_ + (x1_ - x0_) * ix / bins_x, xb = x0_ + (x1_ - x0_) * (ix + 1) / bins_x;
      const double ya = y0_ + (y1_ - y0_) * iy / bins_y, yb = y0_ + (y1_ - y0_) * (iy + 1) / bins_y;
      const int px0 = static_cast<int>(std::floor(Px(xa))),
                px1 = static_cast<int>(std::ceil(Px(xb)));
      const int py0 = static_cast<int>(std::floor(Py(yb))),
                py1 = static_cast<int>(std::ceil(Py(ya)));
      // Square-root scale so sparse bins stay visible.
      canvas_->FillRect(px0, py0, px1 - px0, py1 - py0,
                        image::Mix(image::colors::kWhite, hot, std::sqrt(c / top)));
    }
  }
}

}  // namespace lcplan::train
