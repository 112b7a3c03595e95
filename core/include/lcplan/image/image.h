// A picture canvas: a thin layer over cairo (vector drawing with anti-aliasing and real fonts),
// written out as PNG or SVG.
//
// Coordinates: (x, y) in pixels with (0, 0) at the TOP-LEFT of the picture, x to the right, y
// down (the PNG convention). Callers that draw world data with y up flip it themselves (e.g. map
// rows: y = height - 1 - row). Pixel (px, py) covers [px, px + 1) x [py, py + 1), so its centre is
// (px + 0.5, py + 0.5); a 1 px line along y = 10.5 covers row 10 exactly. Drawing outside the
// canvas is clipped silently, never an error; non-finite coordinates draw nothing.
//
// Drawing is recorded (a cairo recording surface), so the same picture can be written as a PNG
// (rasterised at width x height pixels) and as an SVG (vectors and text stay vectors; Raster
// cells become one embedded image). Text uses the "DejaVu Sans" face through fontconfig
// (Debian fonts-dejavu-core); fontconfig substitutes another face if it is missing.
//
// Thread-safety: a Canvas belongs to one thread at a time (cairo contexts are not thread-safe);
// distinct canvases may be used concurrently. Canvas is move-only.
#ifndef LCPLAN_IMAGE_IMAGE_H_
#define LCPLAN_IMAGE_IMAGE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"

namespace lcplan::image {

struct Rgb {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

namespace colors {
inline constexpr Rgb kWhite{255, 255, 255};
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kGray{128, 128, 128};
inline constexpr Rgb kLightGray{210, 210, 210};
inline constexpr Rgb kRed{220, 40, 40};
inline constexpr Rgb kGreen{30, 160, 60};
inline constexpr Rgb kBlue{40, 90, 220};
inline constexpr Rgb kOrange{245, 140, 20};
inline constexpr Rgb kPurple{150, 60, 190};
inline constexpr Rgb kCyan{0, 170, 200};
inline constexpr Rgb kMagenta{210, 40, 170};
}  // namespace colors

// Linear blend: t = 0 gives a, t = 1 gives b (t clamped to [0, 1]).
Rgb Mix(Rgb a, Rgb b, double t);

// A perceptually ordered colour map (viridis: dark blue, teal, green, yellow); t clamped to
// [0, 1].
Rgb Viridis(double t);

// A width x height grid of colours, row-major, row 0 at the top.
struct Pixels {
  int width = 0;
  int height = 0;
  std::vector<Rgb> rgb;
  // Out-of-range reads return black.
  Rgb at(int x, int y) const;
};

// A point in pixel coordinates.
struct Point {
  double x = 0.0;
  double y = 0.0;
};

enum class Align { kLeft, kCenter, kRight };

struct TextStyle {
  double size_px = 12.0;  // em size of the font, pixels
  bool bold = false;
  // Horizontal placement relative to the x given to Text (the text's left end, middle, right end).
  Align align = Align::kLeft;
  // Rotated 90 degrees counter-clockwise about (x, y) (reads bottom to top, for y-axis labels):
  // the text then runs up from (x, y) and its glyphs stand to the right of x.
  bool vertical = false;
};

struct TextSize {
  double width_px = 0.0;   // longest line's advance
  double height_px = 0.0;  // number of lines x line height
};

class Canvas {
 public:
  // A width x height canvas filled with `background`. Sizes are clamped to >= 0.
  Canvas(int width, int height, Rgb background = colors::kWhite);
  ~Canvas();
  Canvas(Canvas&&) noexcept;
  Canvas& operator=(Canvas&&) noexcept;
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // Rectangle [x, x + w) x [y, y + h), filled with opacity alpha in [0, 1] or outlined (the
  // outline's centre line on the rectangle's edge inset by half its thickness, so it stays inside).
  void FillRect(double x, double y, double w, double h, Rgb color, double alpha = 1.0);
  void StrokeRect(double x, double y, double w, double h, Rgb color, double thickness_px = 1.0);

  // A line from (x0, y0) to (x1, y1), thickness_px wide (>= 0.5), flat ends.
  void Line(double x0, double y0, double x1, double y1, Rgb color, double thickness_px = 1.0);
  // One stroke through `points` (round joins and ends); `closed` joins the last to the first.
  void Polyline(const std::vector<Point>& points, Rgb color, double thickness_px = 1.0,
                bool closed = false);
  // The polygon through `points`, filled with opacity alpha.
  void FillPolygon(const std::vector<Point>& points, Rgb color, double alpha = 1.0);
  // Filled disc (opacity alpha) / ring `thickness_px` wide, centred at (cx, cy).
  void Disc(double cx, double cy, double radius_px, Rgb color, double alpha = 1.0);
  void Circle(double cx, double cy, double radius_px, Rgb color, double thickness_px = 1.0);
  // A line from (x0, y0) to (x1, y1) with an arrow head at (x1, y1); head_px is the head length
  // (default: 35 % of the arrow's length, at least 2 px).
  void Arrow(double x0, double y0, double x1, double y1, Rgb color, double thickness_px = 1.0,
             double head_px = -1.0);

  // `cells` drawn as squares of cell_px pixels (> 0), top-left corner at (x, y), without
  // smoothing between cells.
  void Raster(double x, double y, const Pixels& cells, double cell_px);

  // Draws `text` (UTF-8; '\n' starts a new line) with its top-left corner at (x, y) as placed by
  // style.align and style.vertical.
  void Text(double x, double y, std::string_view text, Rgb color, const TextStyle& style = {});
  // The size Text would use (unrotated).
  TextSize MeasureText(std::string_view text, const TextStyle& style = {}) const;

  // The picture rasterised at width x height pixels.
  Pixels Render() const;

  // Writes the picture. WritePng: 8-bit RGB PNG of width x height pixels. WriteSvg: an SVG of
  // width x height pt (vector shapes and text; Raster cells embedded as images). Write picks the
  // format by the path's extension (".svg", any case, is SVG; anything else PNG). Errors:
  // kInternal naming the path and cairo's reason (cannot open/write), or kInvalidArgument for an
  // empty canvas.
  absl::Status WritePng(const std::string& path) const;
  absl::Status WriteSvg(const std::string& path) const;
  absl::Status Write(const std::string& path) const;

 private:
  struct Cairo;  // the recording surface and its context
  void SetColor(Rgb color, double alpha) const;

  int width_;
  int height_;
  std::unique_ptr<Cairo> cairo_;
};

}  // namespace lcplan::image

#endif  // LCPLAN_IMAGE_IMAGE_H_
