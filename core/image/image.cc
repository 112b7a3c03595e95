#include "lcplan/image/image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <memory>

#include "absl/strings/str_cat.h"

namespace lcplan::image {
namespace {

// 5x7 glyphs, one byte per row (top first), bit 4 = leftmost column.
struct Glyph {
  char c;
  uint8_t rows[7];
};

constexpr Glyph kFont[] = {
    {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x0A, 0x04, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {';', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x04, 0x08}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'[', {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}},
    {']', {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}},
    {'{', {0x02, 0x04, 0x04, 0x08, 0x04, 0x04, 0x02}},
    {'}', {0x08, 0x04, 0x04, 0x02, 0x04, 0x04, 0x08}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {'\\', {0x00, 0x10, 0x08, 0x04, 0x02, 0x01, 0x00}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
    {'\'', {0x04, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00}},
    {'`', {0x08, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00}},
    {'"', {0x0A, 0x0A, 0x00, 0x00, 0x00, 0x00, 0x00}},
    {'!', {0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04}},
    {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'#', {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A}},
    {'*', {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00}},
    {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}},
    {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
    {'|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'@', {0x0E, 0x11, 0x01, 0x0D, 0x15, 0x15, 0x0E}},
    {'&', {0x0C, 0x12, 0x14, 0x08, 0x15, 0x12, 0x0D}},
    {'$', {0x04, 0x0F, 0x14, 0x0E, 0x05, 0x1E, 0x04}},
    {'^', {0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00}},
    {'~', {0x00, 0x00, 0x08, 0x15, 0x02, 0x00, 0x00}},
};

constexpr uint8_t kUnknownGlyph[7] = {0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F};

const uint8_t* GlyphRows(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const Glyph& g : kFont) {
    if (g.c == c) return g.rows;
  }
  return kUnknownGlyph;
}

double Clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

// Distance from (px, py) to the segment (x0, y0)-(x1, y1).
double SegmentDistance(double px, double py, double x0, double y0, double x1, double y1) {
  const double dx = x1 - x0, dy = y1 - y0;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - x0) * dx + (py - y0) * dy) / len2 : 0.0;
  t = Clamp01(t);
  return std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
}

// Closes a FILE* on scope exit.
struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};

}  // namespace

Rgb Mix(Rgb a, Rgb b, double t) {
  t = Clamp01(t);
  auto mix = [t](uint8_t x, uint8_t y) {
    return static_cast<uint8_t>(std::lround(x + (static_cast<double>(y) - x) * t));
  };
  return Rgb{mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Canvas::Canvas(int width, int height, Rgb background)
    : width_(std::max(width, 0)),
      height_(std::max(height, 0)),
      pixels_(static_cast<size_t>(width_) * height_ * 3) {
  Fill(background);
}

void Canvas::Set(int px, int py, Rgb color) {
  if (!Contains(px, py)) return;
  uint8_t* p = &pixels_[(static_cast<size_t>(py) * width_ + px) * 3];
  p[0] = color.r;
  p[1] = color.g;
  p[2] = color.b;
}

Rgb Canvas::Get(int px, int py) const {
  if (!Contains(px, py)) return colors::kBlack;
  const uint8_t* p = &pixels_[(static_cast<size_t>(py) * width_ + px) * 3];
  return Rgb{p[0], p[1], p[2]};
}

void Canvas::Blend(int px, int py, Rgb color, double alpha) {
  if (!Contains(px, py) || alpha <= 0.0) return;
  Set(px, py, alpha >= 1.0 ? color : Mix(Get(px, py), color, alpha));
}

void Canvas::Fill(Rgb color) {
  for (size_t i = 0; i + 2 < pixels_.size(); i += 3) {
    pixels_[i] = color.r;
    pixels_[i + 1] = color.g;
    pixels_[i + 2] = color.b;
  }
}

void Canvas::FillRect(int x0, int y0, int w, int h, Rgb color) {
  const int xa = std::max(x0, 0), xb = std::min(x0 + w, width_);
  const int ya = std::max(y0, 0), yb = std::min(y0 + h, height_);
  for (int y = ya; y < yb; ++y) {
    for (int x = xa; x < xb; ++x) Set(x, y, color);
  }
}

void Canvas::DrawRect(int x0, int y0, int w, int h, Rgb color) {
  if (w <= 0 || h <= 0) return;
  FillRect(x0, y0, w, 1, color);
  FillRect(x0, y0 + h - 1, w, 1, color);
  FillRect(x0, y0, 1, h, color);
  FillRect(x0 + w - 1, y0, 1, h, color);
}

void Canvas::PaintSegment(double x0, double y0, double x1, double y1, double half_width,
                          Rgb color) {
  const double pad = half_width + 1.0;
  const int xa = std::max(0, static_cast<int>(std::floor(std::min(x0, x1) - pad)));
  const int xb = std::min(width_ - 1, static_cast<int>(std::ceil(std::max(x0, x1) + pad)));
  const int ya = std::max(0, static_cast<int>(std::floor(std::min(y0, y1) - pad)));
  const int yb = std::min(height_ - 1, static_cast<int>(std::ceil(std::max(y0, y1) + pad)));
  for (int y = ya; y <= yb; ++y) {
    for (int x = xa; x <= xb; ++x) {
      const double d = SegmentDistance(x + 0.5, y + 0.5, x0, y0, x1, y1);
      Blend(x, y, color, Clamp01(half_width + 0.5 - d));
    }
  }
}

void Canvas::Line(double x0, double y0, double x1, double y1, Rgb color, double thickness_px) {
  if (!std::isfinite(x0 + y0 + x1 + y1)) return;
  PaintSegment(x0, y0, x1, y1, std::max(thickness_px, 1.0) / 2.0, color);
}

void Canvas::Disc(double cx, double cy, double radius_px, Rgb color) {
  if (!std::isfinite(cx + cy + radius_px) || radius_px <= 0) return;
  PaintSegment(cx, cy, cx, cy, radius_px, color);
}

void Canvas::Circle(double cx, double cy, double radius_px, Rgb color, double thickness_px) {
  if (!std::isfinite(cx + cy + radius_px) || radius_px <= 0) return;
  const double half = std::max(thickness_px, 1.0) / 2.0;
  const double pad = radius_px + half + 1.0;
  const int xa = std::max(0, static_cast<int>(std::floor(cx - pad)));
  const int xb = std::min(width_ - 1, static_cast<int>(std::ceil(cx + pad)));
  const int ya = std::max(0, static_cast<int>(std::floor(cy - pad)));
  const int yb = std::min(height_ - 1, static_cast<int>(std::ceil(cy + pad)));
  for (int y = ya; y <= yb; ++y) {
    for (int x = xa; x <= xb; ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      Blend(x, y, color, Clamp01(half + 0.5 - std::abs(d - radius_px)));
    }
  }
}

void Canvas::Arrow(double x0, double y0, double x1, double y1, Rgb color, double thickness_px,
                   double head_px) {
  const double dx = x1 - x0, dy = y1 - y0;
  const double len = std::hypot(dx, dy);
  if (!std::isfinite(len)) return;
  Line(x0, y0, x1, y1, color, thickness_px);
  if (len <= 0) return;
  const double head = head_px > 0 ? head_px : std::max(2.0, 0.35 * len);
  const double ux = dx / len, uy = dy / len;
  // Two barbs at +-28 degrees from the reversed direction.
  const double c = std::cos(0.49), s = std::sin(0.49);
  const double bx1 = -(ux * c - uy * s), by1 = -(ux * s + uy * c);
  const double bx2 = -(ux * c + uy * s), by2 = -(-ux * s + uy * c);
  Line(x1, y1, x1 + head * bx1, y1 + head * by1, color, thickness_px);
  Line(x1, y1, x1 + head * bx2, y1 + head * by2, color, thickness_px);
}

void Canvas::DrawText(int px, int py, std::string_view text, Rgb color, int scale) {
  scale = std::max(scale, 1);
  int cx = px, cy = py;
  for (char c : text) {
    if (c == '\n') {
      cx = px;
      cy += kGlyphHeightPx * scale;
      continue;
    }
    const uint8_t* rows = GlyphRows(c);
    for (int r = 0; r < 7; ++r) {
      for (int col = 0; col < 5; ++col) {
        if (rows[r] & (0x10 >> col))
          FillRect(cx + col * scale, cy + r * scale, scale, scale, color);
      }
    }
    cx += kGlyphWidthPx * scale;
  }
}

int Canvas::TextWidth(std::string_view text, int scale) {
  int best = 0, cur = 0;
  for (char c : text) {
    cur = c == '\n' ? 0 : cur + 1;
    best = std::max(best, cur);
  }
  return best * kGlyphWidthPx * std::max(scale, 1);
}

int Canvas::TextHeight(std::string_view text, int scale) {
  if (text.empty()) return 0;
  const int lines = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  return lines * kGlyphHeightPx * std::max(scale, 1);
}

absl::Status Canvas::WritePng(const std::string& path) const {
  if (width_ == 0 || height_ == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": cannot write an empty image (", width_, "x", height_, ")"));
  }
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) return absl::InternalError(absl::StrCat(path, ": cannot open for writing"));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return absl::InternalError(absl::StrCat(path, ": libpng initialisation failed"));
  }
  std::vector<png_bytep> rows(height_);
  for (int y = 0; y < height_; ++y) {
    rows[y] = const_cast<png_bytep>(&pixels_[static_cast<size_t>(y) * width_ * 3]);
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return absl::InternalError(absl::StrCat(path, ": libpng failed while writing"));
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, width_, height_, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0 || std::ferror(file.get())) {
    return absl::InternalError(absl::StrCat(path, ": write error"));
  }
  return absl::OkStatus();
}

}  // namespace lcplan::image
