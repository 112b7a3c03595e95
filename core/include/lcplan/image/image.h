// A small RGB raster canvas with a few drawing primitives and PNG output (libpng).
//
// Pixel coordinates: (px, py) with (0, 0) at the TOP-LEFT of the image, px to the right, py down
// (the PNG convention). Callers that draw world data with y up flip it themselves (e.g. map rows:
// py = height - 1 - row). Drawing outside the canvas is clipped silently, never an error.
// Coordinates of the line/shape primitives are doubles in pixel units; pixel (px, py) covers
// [px, px + 1) x [py, py + 1), so its centre is (px + 0.5, py + 0.5).
//
// Thread-safety: a Canvas is a plain value; concurrent const use is safe, mutation needs external
// synchronisation. WritePng keeps no state.
#ifndef LCPLAN_IMAGE_IMAGE_H_
#define LCPLAN_IMAGE_IMAGE_H_

#include <cstdint>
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

// Height of DrawText's glyphs in pixels at scale 1 (5x7 font plus one pixel of spacing).
inline constexpr int kGlyphWidthPx = 6;
inline constexpr int kGlyphHeightPx = 8;

class Canvas {
 public:
  // A width x height canvas filled with `background`. Sizes are clamped to >= 0.
  Canvas(int width, int height, Rgb background = colors::kWhite);

  int width() const { return width_; }
  int height() const { return height_; }

  bool Contains(int px, int py) const { return px >= 0 && py >= 0 && px < width_ && py < height_; }
  // Out-of-range Set is ignored; out-of-range Get returns black.
  void Set(int px, int py, Rgb color);
  Rgb Get(int px, int py) const;
  // Blends `color` into the pixel with opacity alpha in [0, 1].
  void Blend(int px, int py, Rgb color, double alpha);

  void Fill(Rgb color);
  // Pixels px in [x0, x0 + w), py in [y0, y0 + h).
  void FillRect(int x0, int y0, int w, int h, Rgb color);
  // One-pixel outline of the same rectangle.
  void DrawRect(int x0, int y0, int w, int h, Rgb color);

  // A line from (x0, y0) to (x1, y1) in pixel coordinates, `thickness_px` wide (>= 1), with
  // anti-aliased edges.
  void Line(double x0, double y0, double x1, double y1, Rgb color, double thickness_px = 1.0);
  // Filled disc / one-pixel-wide ring (thickness_px) centred at (cx, cy), anti-aliased.
  void Disc(double cx, double cy, double radius_px, Rgb color);
  void Circle(double cx, double cy, double radius_px, Rgb color, double thickness_px = 1.0);
  // A line from (x0, y0) to (x1, y1) with an arrow head at (x1, y1); head_px is the head length
  // (default: 35 % of the arrow's length, at least 2 px).
  void Arrow(double x0, double y0, double x1, double y1, Rgb color, double thickness_px = 1.0,
             double head_px = -1.0);

  // Draws `text` with the built-in 5x7 font, top-left corner at (px, py), each font pixel a
  // scale x scale block. Supported: printable ASCII (lower case drawn as upper case); other
  // characters draw as a hollow box. '\n' starts a new line.
  void DrawText(int px, int py, std::string_view text, Rgb color, int scale = 1);
  // Width/height in pixels that DrawText would use.
  static int TextWidth(std::string_view text, int scale = 1);
  static int TextHeight(std::string_view text, int scale = 1);

  // Raw row-major RGB bytes, 3 * width * height, row 0 at the top.
  const std::vector<uint8_t>& pixels() const { return pixels_; }

  // Writes an 8-bit RGB PNG. Errors: kInternal naming the path (cannot open/write), or
  // kInvalidArgument for an empty canvas.
  absl::Status WritePng(const std::string& path) const;

 private:
  // Distance-based coverage painter shared by Line/Disc/Circle.
  void PaintSegment(double x0, double y0, double x1, double y1, double half_width, Rgb color);

  int width_;
  int height_;
  std::vector<uint8_t> pixels_;
};

}  // namespace lcplan::image

#endif  // LCPLAN_IMAGE_IMAGE_H_
