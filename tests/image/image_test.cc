#include "lcplan/image/image.h"

#include <png.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "gtest/gtest.h"

namespace lcplan::image {
namespace {

TEST(CanvasTest, SetGetAndClipping) {
  Canvas c(4, 3, colors::kWhite);
  EXPECT_EQ(c.width(), 4);
  EXPECT_EQ(c.height(), 3);
  EXPECT_EQ(c.Get(0, 0), colors::kWhite);
  c.Set(2, 1, colors::kRed);
  EXPECT_EQ(c.Get(2, 1), colors::kRed);
  c.Set(-1, 0, colors::kRed);  // ignored
  c.Set(4, 0, colors::kRed);   // ignored
  EXPECT_EQ(c.Get(9, 9), colors::kBlack);
  EXPECT_EQ(c.pixels().size(), 4u * 3u * 3u);
}

TEST(CanvasTest, FillRectClipsToCanvas) {
  Canvas c(5, 5, colors::kWhite);
  c.FillRect(3, 3, 10, 10, colors::kBlue);
  EXPECT_EQ(c.Get(4, 4), colors::kBlue);
  EXPECT_EQ(c.Get(3, 3), colors::kBlue);
  EXPECT_EQ(c.Get(2, 3), colors::kWhite);
}

TEST(CanvasTest, LineCoversItsPixelsAndNotOthers) {
  Canvas c(20, 20, colors::kWhite);
  c.Line(2, 10.5, 18, 10.5, colors::kBlack, 1.0);
  for (int x = 3; x < 17; ++x) EXPECT_EQ(c.Get(x, 10), colors::kBlack) << x;
  EXPECT_EQ(c.Get(10, 5), colors::kWhite);
  EXPECT_EQ(c.Get(10, 14), colors::kWhite);
}

TEST(CanvasTest, DiscAndCircle) {
  Canvas c(40, 40, colors::kWhite);
  c.Disc(20, 20, 5, colors::kGreen);
  EXPECT_EQ(c.Get(20, 20), colors::kGreen);
  EXPECT_EQ(c.Get(20, 29), colors::kWhite);
  c.Circle(20, 20, 12, colors::kRed, 1.0);
  EXPECT_EQ(c.Get(20, 20), colors::kGreen);
  EXPECT_NE(c.Get(20 + 11, 19), colors::kWhite);  // pixel centre (31.5, 19.5) is ~11.5 away
}

TEST(CanvasTest, ArrowDrawsAHead) {
  Canvas c(40, 40, colors::kWhite);
  c.Arrow(5, 20, 35, 20, colors::kBlack, 1.0, 6.0);
  // Barbs go back and to both sides of the tip.
  int above = 0, below = 0;
  for (int x = 28; x < 35; ++x) {
    for (int y = 14; y < 19; ++y) above += c.Get(x, y) != colors::kWhite;
    for (int y = 21; y < 26; ++y) below += c.Get(x, y) != colors::kWhite;
  }
  EXPECT_GT(above, 2);
  EXPECT_GT(below, 2);
}

TEST(CanvasTest, TextUsesFontAndMeasures) {
  Canvas c(60, 20, colors::kWhite);
  c.DrawText(1, 1, "1.5", colors::kBlack);
  // '1' has its stem in column 2 of the glyph, every row but the first.
  EXPECT_EQ(c.Get(1 + 2, 1 + 3), colors::kBlack);
  EXPECT_EQ(Canvas::TextWidth("abc"), 3 * kGlyphWidthPx);
  EXPECT_EQ(Canvas::TextHeight("a\nb", 2), 2 * kGlyphHeightPx * 2);
  Canvas big(60, 30, colors::kWhite);
  big.DrawText(0, 0, "A", colors::kBlack, 3);
  EXPECT_EQ(big.Get(0, 3 * 3), colors::kBlack);  // left stroke of 'A', row 3
  int ink = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 60; ++x) ink += big.Get(x, y) == colors::kBlack;
  EXPECT_EQ(ink % 9, 0);  // whole 3x3 blocks
}

TEST(CanvasTest, MixBlends) {
  EXPECT_EQ(Mix(colors::kBlack, colors::kWhite, 0.0), colors::kBlack);
  EXPECT_EQ(Mix(colors::kBlack, colors::kWhite, 1.0), colors::kWhite);
  EXPECT_EQ(Mix(Rgb{0, 0, 0}, Rgb{200, 100, 50}, 0.5), (Rgb{100, 50, 25}));
}

// Reads a PNG back with libpng and checks size and a few pixels.
TEST(CanvasTest, WritePngRoundTrips) {
  Canvas c(7, 5, colors::kWhite);
  c.Set(0, 0, colors::kRed);
  c.Set(6, 4, colors::kBlue);
  const std::string path =
      (std::filesystem::temp_directory_path() / "lcplan_image_test.png").string();
  ASSERT_TRUE(c.WritePng(path).ok());

  FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_read_info(png, info);
  ASSERT_EQ(png_get_image_width(png, info), 7u);
  ASSERT_EQ(png_get_image_height(png, info), 5u);
  ASSERT_EQ(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
  std::vector<uint8_t> row(7 * 3);
  std::vector<std::vector<uint8_t>> rows;
  for (int y = 0; y < 5; ++y) {
    png_read_row(png, row.data(), nullptr);
    rows.push_back(row);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  std::filesystem::remove(path);
  EXPECT_EQ(rows[0][0], colors::kRed.r);
  EXPECT_EQ(rows[0][1], colors::kRed.g);
  EXPECT_EQ(rows[4][6 * 3 + 2], colors::kBlue.b);
  EXPECT_EQ(rows[2][3 * 3], 255);
}

TEST(CanvasTest, WritePngErrorsNameThePath) {
  Canvas c(3, 3);
  absl::Status s = c.WritePng("/nonexistent-dir/x.png");
  EXPECT_EQ(s.code(), absl::StatusCode::kInternal);
  EXPECT_NE(s.message().find("/nonexistent-dir/x.png"), std::string::npos);
  Canvas empty(0, 5);
  EXPECT_EQ(empty.WritePng("/tmp/never.png").code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace lcplan::image
