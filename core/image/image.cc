#include "lcplan/image/image.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace lcplan::image {

struct Canvas::Cairo {
  cairo_surface_t* surface = nullptr;  // owned: a recording surface of width x height
  cairo_t* cr = nullptr;               // owned
  ~Cairo() {
    if (cr != nullptr) cairo_destroy(cr);
    if (surface != nullptr) cairo_surface_destroy(surface);
  }
};

namespace {

// The font face of every Text (fontconfig resolves it; Debian fonts-dejavu-core ships it).
constexpr char kFontFamily[] = "DejaVu Sans";

// The lines of `text`, split at '\n'.
std::vector<std::string> Lines(std::string_view text) {
  std::vector<std::string> lines(1);
  for (char c : text) {
    if (c == '\n') {
      lines.emplace_back();
    } else {
      lines.back().push_back(c);
    }
  }
  return lines;
}

double Clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

bool Finite(std::initializer_list<double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

void SelectFont(cairo_t* cr, const TextStyle& style) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         style.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, std::max(style.size_px, 1.0));
}

// Owns a cairo surface for the scope.
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;

// Paints `recording` onto `target` and returns cairo's status of the whole operation.
cairo_status_t Replay(cairo_surface_t* recording, cairo_surface_t* target) {
  cairo_t* cr = cairo_create(target);
  cairo_set_source_surface(cr, recording, 0, 0);
  cairo_paint(cr);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  return status;
}

absl::Status CairoError(const std::string& path, cairo_status_t status) {
  return absl::InternalError(
      absl::StrCat(path, ": cannot write the picture (", cairo_status_to_string(status), ")"));
}

// 16 samples of matplotlib's viridis, evenly spaced from t = 0 to t = 1.
constexpr std::array<Rgb, 16> kViridis = {{{68, 1, 84},
                                           {72, 26, 108},
                                           {71, 47, 125},
                                           {65, 68, 135},
                                           {57, 86, 140},
                                           {49, 104, 142},
                                           {42, 120, 142},
                                           {35, 136, 142},
                                           {31, 152, 139},
                                           {34, 168, 132},
                                           {53, 183, 121},
                                           {84, 197, 104},
                                           {122, 209, 81},
                                           {165, 219, 54},
                                           {210, 226, 27},
                                           {253, 231, 37}}};

}  // namespace

Rgb Mix(Rgb a, Rgb b, double t) {
  t = Clamp01(t);
  auto mix = [t](uint8_t x, uint8_t y) {
    return static_cast<uint8_t>(std::lround(x + (static_cast<double>(y) - x) * t));
  };
  return Rgb{mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Rgb Viridis(double t) {
  const double u = Clamp01(std::isfinite(t) ? t : 0.0) * (kViridis.size() - 1);
  const size_t i = std::min(static_cast<size_t>(u), kViridis.size() - 2);
  return Mix(kViridis[i], kViridis[i + 1], u - i);
}

Rgb Pixels::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return colors::kBlack;
  return rgb[static_cast<size_t>(y) * width + x];
}

Canvas::Canvas(int width, int height, Rgb background)
    : width_(std::max(width, 0)), height_(std::max(height, 0)), cairo_(std::make_unique<Cairo>()) {
  const cairo_rectangle_t extents{0, 0, static_cast<double>(width_), static_cast<double>(height_)};
  cairo_->surface = cairo_recording_surface_create(CAIRO_CONTENT_COLOR, &extents);
  cairo_->cr = cairo_create(cairo_->surface);
  SetColor(background, 1.0);
  cairo_paint(cairo_->cr);
}

Canvas::~Canvas() = default;
Canvas::Canvas(Canvas&&) noexcept = default;
Canvas& Canvas::operator=(Canvas&&) noexcept = default;

void Canvas::SetColor(Rgb c, double alpha) const {
  cairo_set_source_rgba(cairo_->cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, Clamp01(alpha));
}

void Canvas::FillRect(double x, double y, double w, double h, Rgb color, double alpha) {
  if (!Finite({x, y, w, h}) || w <= 0 || h <= 0) return;
  cairo_rectangle(cairo_->cr, x, y, w, h);
  SetColor(color, alpha);
  cairo_fill(cairo_->cr);
}

void Canvas::StrokeRect(double x, double y, double w, double h, Rgb color, double thickness_px) {
  if (!Finite({x, y, w, h, thickness_px}) || w <= 0 || h <= 0) return;
  const double t = std::max(thickness_px, 0.5);
  cairo_rectangle(cairo_->cr, x + t / 2, y + t / 2, std::max(w - t, 0.0), std::max(h - t, 0.0));
  SetColor(color, 1.0);
  cairo_set_line_width(cairo_->cr, t);
  cairo_set_line_join(cairo_->cr, CAIRO_LINE_JOIN_MITER);
  cairo_stroke(cairo_->cr);
}

void Canvas::Line(double x0, double y0, double x1, double y1, Rgb color, double thickness_px) {
  if (!Finite({x0, y0, x1, y1, thickness_px})) return;
  cairo_t* cr = cairo_->cr;
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  SetColor(color, 1.0);
  cairo_set_line_width(cr, std::max(thickness_px, 0.5));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_stroke(cr);
}

void Canvas::Polyline(const std::vector<Point>& points, Rgb color, double thickness_px,
                      bool closed) {
  if (points.size() < 2 || !std::isfinite(thickness_px)) return;
  cairo_t* cr = cairo_->cr;
  bool started = false;
  for (const Point& p : points) {
    if (!Finite({p.x, p.y})) continue;
    started ? cairo_line_to(cr, p.x, p.y) : cairo_move_to(cr, p.x, p.y);
    started = true;
  }
  if (closed) cairo_close_path(cr);
  SetColor(color, 1.0);
  cairo_set_line_width(cr, std::max(thickness_px, 0.5));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke(cr);
}

void Canvas::FillPolygon(const std::vector<Point>& points, Rgb color, double alpha) {
  if (points.size() < 3) return;
  cairo_t* cr = cairo_->cr;
  bool started = false;
  for (const Point& p : points) {
    if (!Finite({p.x, p.y})) continue;
    started ? cairo_line_to(cr, p.x, p.y) : cairo_move_to(cr, p.x, p.y);
    started = true;
  }
  cairo_close_path(cr);
  SetColor(color, alpha);
  cairo_fill(cr);
}

void Canvas::Disc(double cx, double cy, double radius_px, Rgb color, double alpha) {
  if (!Finite({cx, cy, radius_px}) || radius_px <= 0) return;
  cairo_new_sub_path(cairo_->cr);
  cairo_arc(cairo_->cr, cx, cy, radius_px, 0, 2 * M_PI);
  SetColor(color, alpha);
  cairo_fill(cairo_->cr);
}

void Canvas::Circle(double cx, double cy, double radius_px, Rgb color, double thickness_px) {
  if (!Finite({cx, cy, radius_px, thickness_px}) || radius_px <= 0) return;
  cairo_new_sub_path(cairo_->cr);
  cairo_arc(cairo_->cr, cx, cy, radius_px, 0, 2 * M_PI);
  SetColor(color, 1.0);
  cairo_set_line_width(cairo_->cr, std::max(thickness_px, 0.5));
  cairo_stroke(cairo_->cr);
}

void Canvas::Arrow(double x0, double y0, double x1, double y1, Rgb color, double thickness_px,
                   double head_px) {
  const double dx = x1 - x0, dy = y1 - y0;
  const double len = std::hypot(dx, dy);
  if (!Finite({len, thickness_px})) return;
  const double head = head_px > 0 ? head_px : std::max(2.0, 0.35 * len);
  if (len <= 0) return;
  const double ux = dx / len, uy = dy / len;
  // The shaft stops inside the head so its flat end does not poke through the tip.
  const double shaft = std::max(0.0, len - 0.5 * head);
  Line(x0, y0, x0 + ux * shaft, y0 + uy * shaft, color, thickness_px);
  // A filled head: the tip and two barbs at +-28 degrees from the reversed direction.
  const double c = std::cos(0.49), s = std::sin(0.49);
  FillPolygon({{x1, y1},
               {x1 - head * (ux * c - uy * s), y1 - head * (ux * s + uy * c)},
               {x1 - head * (ux * c + uy * s), y1 - head * (-ux * s + uy * c)}},
              color);
}

void Canvas::Raster(double x, double y, const Pixels& cells, double cell_px) {
  if (!Finite({x, y, cell_px}) || cell_px <= 0 || cells.width <= 0 || cells.height <= 0 ||
      cells.rgb.size() != static_cast<size_t>(cells.width) * cells.height) {
    return;
  }
  SurfacePtr image(cairo_image_surface_create(CAIRO_FORMAT_RGB24, cells.width, cells.height));
  cairo_surface_flush(image.get());
  unsigned char* data = cairo_image_surface_get_data(image.get());
  const int stride = cairo_image_surface_get_stride(image.get());
  if (data == nullptr) return;  // out of memory: cairo reports it through the surface
  for (int row = 0; row < cells.height; ++row) {
    auto* out = reinterpret_cast<uint32_t*>(data + static_cast<size_t>(row) * stride);
    for (int col = 0; col < cells.width; ++col) {
      const Rgb c = cells.rgb[static_cast<size_t>(row) * cells.width + col];
      out[col] = (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | c.b;
    }
  }
  cairo_surface_mark_dirty(image.get());
  cairo_t* cr = cairo_->cr;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, cell_px, cell_px);
  cairo_set_source_surface(cr, image.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0, 0, cells.width, cells.height);
  cairo_fill(cr);
  cairo_restore(cr);
}

void Canvas::Text(double x, double y, std::string_view text, Rgb color, const TextStyle& style) {
  if (!Finite({x, y}) || text.empty()) return;
  cairo_t* cr = cairo_->cr;
  cairo_save(cr);
  SelectFont(cr, style);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  cairo_translate(cr, x, y);
  if (style.vertical) cairo_rotate(cr, -M_PI / 2);
  SetColor(color, 1.0);
  int line_index = 0;
  for (const std::string& s : Lines(text)) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, s.c_str(), &ext);
    double left = 0.0;
    if (style.align == Align::kCenter) left = -ext.x_advance / 2;
    if (style.align == Align::kRight) left = -ext.x_advance;
    cairo_move_to(cr, left, font.ascent + line_index * font.height);
    cairo_show_text(cr, s.c_str());
    ++line_index;
  }
  cairo_restore(cr);
}

TextSize Canvas::MeasureText(std::string_view text, const TextStyle& style) const {
  if (text.empty()) return {};
  cairo_t* cr = cairo_->cr;
  cairo_save(cr);
  SelectFont(cr, style);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  TextSize size;
  for (const std::string& s : Lines(text)) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, s.c_str(), &ext);
    size.width_px = std::max(size.width_px, ext.x_advance);
    size.height_px += font.height;
  }
  cairo_restore(cr);
  return size;
}

Pixels Canvas::Render() const {
  Pixels out{width_, height_, {}};
  if (width_ == 0 || height_ == 0) return out;
  SurfacePtr image(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_));
  if (Replay(cairo_->surface, image.get()) != CAIRO_STATUS_SUCCESS) return Pixels{};
  cairo_surface_flush(image.get());
  const unsigned char* data = cairo_image_surface_get_data(image.get());
  const int stride = cairo_image_surface_get_stride(image.get());
  out.rgb.resize(static_cast<size_t>(width_) * height_);
  for (int row = 0; row < height_; ++row) {
    const auto* in = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(row) * stride);
    for (int col = 0; col < width_; ++col) {
      const uint32_t v = in[col];
      out.rgb[static_cast<size_t>(row) * width_ + col] =
          Rgb{static_cast<uint8_t>(v >> 16), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
    }
  }
  return out;
}

absl::Status Canvas::WritePng(const std::string& path) const {
  if (width_ == 0 || height_ == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": cannot write an empty image (", width_, "x", height_, ")"));
  }
  SurfacePtr image(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_));
  cairo_status_t status = Replay(cairo_->surface, image.get());
  if (status == CAIRO_STATUS_SUCCESS)
    status = cairo_surface_write_to_png(image.get(), path.c_str());
  return status == CAIRO_STATUS_SUCCESS ? absl::OkStatus() : CairoError(path, status);
}

absl::Status Canvas::WriteSvg(const std::string& path) const {
  if (width_ == 0 || height_ == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": cannot write an empty image (", width_, "x", height_, ")"));
  }
  SurfacePtr svg(cairo_svg_surface_create(path.c_str(), width_, height_));
  cairo_status_t status = cairo_surface_status(svg.get());
  if (status == CAIRO_STATUS_SUCCESS) status = Replay(cairo_->surface, svg.get());
  cairo_surface_finish(svg.get());
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(svg.get());
  return status == CAIRO_STATUS_SUCCESS ? absl::OkStatus() : CairoError(path, status);
}

absl::Status Canvas::Write(const std::string& path) const {
  return absl::EndsWithIgnoreCase(path, ".svg") ? WriteSvg(path) : WritePng(path);
}

}  // namespace lcplan::image
