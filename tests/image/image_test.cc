#include "lcplan/image/image.h"

#include <cairo.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gtest/gtest.h"

namespace lcplan::image {
namespace {

int Ink(const Pixels& p, int x0, int y0, int x1, int y1, Rgb background = colors::kWhite) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += p.at(x, y) != background;
  return n;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("lcplan_image_test_" + name)).string();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CanvasTest, BackgroundAndRectanglesCoverWholePixels) {
  Canvas c(5, 4, colors::kBlue);
  c.FillRect(3, 2, 10, 10, colors::kRed);  // clipped at the canvas edge
  const Pixels p = c.Render();
  ASSERT_EQ(p.width, 5);
  ASSERT_EQ(p.height, 4);
  EXPECT_EQ(p.at(0, 0), colors::kBlue);
  EXPECT_EQ(p.at(3, 2), colors::kRed);
  EXPECT_EQ(p.at(4, 3), colors::kRed);
  EXPECT_EQ(p.at(2, 2), colors::kBlue);
  EXPECT_EQ(p.at(3, 1), colors::kBlue);
  EXPECT_EQ(p.at(9, 9), colors::kBlack);  // out of range
}

TEST(CanvasTest, LineCoversItsPixelsAndNotOthers) {
  Canvas c(20, 20);
  c.Line(2, 10.5, 18, 10.5, colors::kBlack, 1.0);
  const Pixels p = c.Render();
  for (int x = 2; x < 18; ++x) EXPECT_EQ(p.at(x, 10), colors::kBlack) << x;
  EXPECT_EQ(p.at(10, 9), colors::kWhite);
  EXPECT_EQ(p.at(10, 11), colors::kWhite);
  EXPECT_EQ(p.at(1, 10), colors::kWhite);
  EXPECT_EQ(p.at(18, 10), colors::kWhite);
}

TEST(CanvasTest, DiagonalLinesAreAntiAliased) {
  Canvas c(40, 40);
  c.Line(2, 3, 37, 30, colors::kBlack, 1.5);
  const Pixels p = c.Render();
  int partial = 0, full = 0;
  for (const Rgb& v : p.rgb) {
    partial += v != colors::kWhite && v != colors::kBlack;
    full += v == colors::kBlack;
  }
  EXPECT_GT(partial, 30);  // edge pixels are blended, not stair steps
  EXPECT_GT(full, 5);
}

TEST(CanvasTest, DiscCircleAndPolygon) {
  Canvas c(40, 40);
  c.Disc(20, 20, 5, colors::kGreen);
  c.Circle(20, 20, 12, colors::kRed, 2.0);
  c.FillPolygon({{1, 1}, {8, 1}, {1, 8}}, colors::kBlue);
  const Pixels p = c.Render();
  EXPECT_EQ(p.at(20, 20), colors::kGreen);
  EXPECT_EQ(p.at(22, 22), colors::kGreen);
  EXPECT_EQ(p.at(20, 28), colors::kWhite);                         // between disc and ring
  EXPECT_NE(p.at(31, 19), colors::kWhite);                         // on the ring (11.5..12.5 px)
  EXPECT_EQ(p.at(36, 20), colors::kWhite);                         // outside the ring
  EXPECT_EQ(p.at(2, 2), colors::kBlue);                            // inside the triangle
  EXPECT_EQ(p.at(7, 7), colors::kWhite);                           // past its hypotenuse
  EXPECT_EQ(Ink(p, 0, 0, 40, 40), Ink(c.Render(), 0, 0, 40, 40));  // rendering is repeatable
}

TEST(CanvasTest, ArrowDrawsAHead) {
  Canvas c(40, 40);
  c.Arrow(5, 20, 35, 20, colors::kBlack, 1.0, 8.0);
  const Pixels p = c.Render();
  // The head spreads to both sides of the shaft near the tip, not near the tail.
  EXPECT_GT(Ink(p, 28, 16, 35, 19), 2);
  EXPECT_GT(Ink(p, 28, 21, 35, 24), 2);
  EXPECT_EQ(Ink(p, 5, 16, 20, 19), 0);
}

TEST(CanvasTest, RasterCellsAreSharpSquares) {
  Pixels cells{2, 2, {colors::kRed, colors::kGreen, colors::kBlue, colors::kBlack}};
  Canvas c(12, 12);
  c.Raster(2, 2, cells, 4.0);
  const Pixels p = c.Render();
  EXPECT_EQ(p.at(2, 2), colors::kRed);
  EXPECT_EQ(p.at(5, 5), colors::kRed);  // no smoothing up to the cell's last pixel
  EXPECT_EQ(p.at(6, 2), colors::kGreen);
  EXPECT_EQ(p.at(2, 6), colors::kBlue);
  EXPECT_EQ(p.at(9, 9), colors::kBlack);
  EXPECT_EQ(p.at(10, 10), colors::kWhite);
  EXPECT_EQ(p.at(1, 1), colors::kWhite);
}

TEST(CanvasTest, TextInksInsideItsMeasuredBox) {
  Canvas c(200, 60);
  const TextStyle style{.size_px = 20};
  const TextSize size = c.MeasureText("Hg 1.5 m", style);
  EXPECT_GT(size.width_px, 50);
  EXPECT_LT(size.width_px, 120);
  EXPECT_GT(size.height_px, 20);
  EXPECT_LT(size.height_px, 30);
  c.Text(10, 10, "Hg 1.5 m", colors::kBlack, style);
  const Pixels p = c.Render();
  const int w = static_cast<int>(size.width_px), h = static_cast<int>(size.height_px);
  EXPECT_GT(Ink(p, 10, 10, 10 + w + 1, 10 + h + 1), 100);
  EXPECT_EQ(Ink(p, 0, 0, 200, 60) - Ink(p, 8, 8, 10 + w + 3, 10 + h + 3), 0);
  // Two lines are twice as tall; a bigger size is wider.
  EXPECT_DOUBLE_EQ(c.MeasureText("a\nb", style).height_px, 2 * c.MeasureText("a", style).height_px);
  EXPECT_GT(c.MeasureText("abc", {.size_px = 30}).width_px, c.MeasureText("abc", style).width_px);
}

TEST(CanvasTest, TextAlignmentAndVertical) {
  Canvas c(200, 200);
  c.Text(100, 10, "right", colors::kBlack, {.size_px = 16, .align = Align::kRight});
  c.Text(50, 190, "up", colors::kBlack, {.size_px = 16, .vertical = true});
  const Pixels p = c.Render();
  EXPECT_GT(Ink(p, 40, 5, 100, 35), 30);
  EXPECT_EQ(Ink(p, 101, 0, 200, 40), 0);    // right-aligned: nothing past x
  EXPECT_GT(Ink(p, 50, 160, 75, 190), 30);  // runs up from (50, 190), glyphs right of x
  EXPECT_EQ(Ink(p, 0, 150, 49, 200), 0);
  EXPECT_EQ(Ink(p, 0, 191, 200, 200), 0);
}

TEST(CanvasTest, MixAndViridis) {
  EXPECT_EQ(Mix(colors::kBlack, colors::kWhite, 0.0), colors::kBlack);
  EXPECT_EQ(Mix(colors::kBlack, colors::kWhite, 1.0), colors::kWhite);
  EXPECT_EQ(Mix(Rgb{0, 0, 0}, Rgb{200, 100, 50}, 0.5), (Rgb{100, 50, 25}));
  EXPECT_EQ(Viridis(0.0), (Rgb{68, 1, 84}));
  EXPECT_EQ(Viridis(1.0), (Rgb{253, 231, 37}));
  EXPECT_EQ(Viridis(-3.0), Viridis(0.0));
  EXPECT_EQ(Viridis(7.0), Viridis(1.0));
  // Brightness grows along the map.
  const auto luma = [](Rgb c) { return 0.3 * c.r + 0.59 * c.g + 0.11 * c.b; };
  for (int i = 0; i < 10; ++i) EXPECT_LT(luma(Viridis(i / 10.0)), luma(Viridis((i + 1) / 10.0)));
}

// Reads a PNG back with cairo and checks its size and a few pixels.
TEST(CanvasTest, WritePngRoundTrips) {
  Canvas c(7, 5);
  c.FillRect(0, 0, 1, 1, colors::kRed);
  c.FillRect(6, 4, 1, 1, colors::kBlue);
  const std::string path = TempPath("round_trip.png");
  ASSERT_TRUE(c.Write(path).ok());
  EXPECT_EQ(ReadAll(path).substr(1, 3), "PNG");
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png), 7);
  EXPECT_EQ(cairo_image_surface_get_height(png), 5);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const int stride = cairo_image_surface_get_stride(png);
  const auto pixel = [&](int x, int y) {
    return *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x) & 0xFFFFFF;
  };
  EXPECT_EQ(pixel(0, 0), 0xDC2828u);  // kRed
  EXPECT_EQ(pixel(6, 4), 0x285ADCu);  // kBlue
  EXPECT_EQ(pixel(3, 2), 0xFFFFFFu);
  cairo_surface_destroy(png);
  std::filesystem::remove(path);
}

TEST(CanvasTest, WriteSvgKeepsVectorsAndText) {
  Canvas c(120, 80);
  c.Line(0, 0, 120, 80, colors::kRed, 2.0);
  c.Text(5, 5, "scale", colors::kBlack);
  c.Raster(0, 0, Pixels{1, 1, {colors::kGreen}}, 10.0);
  const std::string path = TempPath("vectors.SVG");
  ASSERT_TRUE(c.Write(path).ok());
  const std::string svg = ReadAll(path);
  std::filesystem::remove(path);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"120pt\""), std::string::npos);
  EXPECT_NE(svg.find("<path"), std::string::npos);    // the line stays a vector
  EXPECT_NE(svg.find("<image"), std::string::npos);   // the raster is embedded
  EXPECT_NE(svg.find("<symbol"), std::string::npos);  // glyphs of the text
}

TEST(CanvasTest, WriteErrorsNameThePath) {
  Canvas c(3, 3);
  for (const char* path : {"/nonexistent-dir/x.png", "/nonexistent-dir/x.svg"}) {
    absl::Status s = c.Write(path);
    EXPECT_EQ(s.code(), absl::StatusCode::kInternal) << path;
    EXPECT_NE(s.message().find(path), std::string::npos) << s;
  }
  Canvas empty(0, 5);
  EXPECT_EQ(empty.WritePng(TempPath("never.png")).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(empty.WriteSvg(TempPath("never.svg")).code(), absl::StatusCode::kInvalidArgument);
}

TEST(CanvasTest, NonFiniteCoordinatesDrawNothing) {
  Canvas c(10, 10);
  const double nan = std::nan("");
  c.Line(nan, 0, 5, 5, colors::kBlack);
  c.Disc(5, nan, 3, colors::kBlack);
  c.FillRect(0, 0, nan, 3, colors::kBlack);
  c.Text(nan, 1, "x", colors::kBlack);
  EXPECT_EQ(Ink(c.Render(), 0, 0, 10, 10), 0);
}

}  // namespace
}  // namespace lcplan::image
