// Small plotting helpers on core/image (cairo) for lcplan-train's pictures (private to the tool).
#ifndef LCPLAN_TOOLS_TRAIN_PLOT_H_
#define LCPLAN_TOOLS_TRAIN_PLOT_H_

#include <string>
#include <utility>
#include <vector>

#include "lcplan/image/image.h"

namespace lcplan::train {

// A rectangular plot area on a canvas mapping data (x, y) (y up) to pixels. Borrows the canvas,
// which must outlive the Axes.
class Axes {
 public:
  // Plot area [left, left + width) x [top, top + height) in pixels; data ranges [x0, x1] x [y0,
  // y1].
  Axes(image::Canvas* canvas, int left, int top, int width, int height, double x0, double x1,
       double y0, double y1);
  double Px(double x) const;
  double Py(double y) const;
  // Frame, title above, ticks with labels at round values along both axes, axis labels.
  void Frame(const std::string& title, const std::string& x_label, const std::string& y_label);
  void Point(double x, double y, image::Rgb color, double radius_px = 1.8);
  void Segment(double xa, double ya, double xb, double yb, image::Rgb color,
               double thickness = 1.0);
  // A polyline through (xs[i], ys[i]).
  void Polyline(const std::vector<double>& xs, const std::vector<double>& ys, image::Rgb color,
                double thickness = 1.8);
  // A bins_x x bins_y heat map (counts row-major [ix][iy]) over the data ranges, white to `hot`.
  void HeatMap(const std::vector<double>& counts, int bins_x, int bins_y, image::Rgb hot);

 private:
  image::Canvas* canvas_;
  int left_, top_, width_, height_;
  double x0_, x1_, y0_, y1_;
};

// One row of colour swatches with their labels, starting at (left, top) pixels.
void Legend(image::Canvas* canvas, double left, double top,
            const std::vector<std::pair<image::Rgb, std::string>>& entries);

// Round tick values ("1, 2, 5 x 10^k" steps) covering [lo, hi], about `target` of them.
std::vector<double> NiceTicks(double lo, double hi, int target = 5);

}  // namespace lcplan::train

#endif  // LCPLAN_TOOLS_TRAIN_PLOT_H_
