// ROS map_server maps and occupancy images: the occupancy rule (thresholds, negate, unknown,
// modes), the row flip, the origin applied to every world <-> cell conversion, and a named error
// for every kind of malformed input.
#include "lcplan/mapfile/map_file.h"

#include <png.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/map/collision.h"
#include "lcplan/map/free_space.h"
#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::mapfile {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr char kYaml[] = R"(image: room.pgm
resolution: 0.05
origin: [-12.5, -7.3, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
)";

// A P5 PGM of `pixels` (row 0 at the top).
std::string Pgm(int w, int h, const std::vector<uint8_t>& pixels, int maxval = 255) {
  std::string s =
      "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n" + std::to_string(maxval) + "\n";
  s.append(pixels.begin(), pixels.end());
  return s;
}

std::string Png(int w, int h, const std::vector<uint8_t>& pixels, uint32_t format) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = w;
  png.height = h;
  png.format = format;
  png_alloc_size_t size = 0;
  EXPECT_TRUE(png_image_write_to_memory(&png, nullptr, &size, 0, pixels.data(), 0, nullptr));
  std::string out(size, '\0');
  EXPECT_TRUE(png_image_write_to_memory(&png, out.data(), &size, 0, pixels.data(), 0, nullptr));
  out.resize(size);
  return out;
}

// Blocked flags of a one-row gray image under `rule`, left to right.
std::vector<uint8_t> Blocked(const std::vector<uint8_t>& values, const OccupancyRule& rule) {
  absl::StatusOr<RasterImage> image =
      DecodePgm(Pgm(static_cast<int>(values.size()), 1, values), "row.pgm");
  EXPECT_TRUE(image.ok()) << image.status();
  absl::StatusOr<std::vector<uint8_t>> b = BlockedCells(*image, rule);
  EXPECT_TRUE(b.ok()) << b.status();
  return b.ok() ? *b : std::vector<uint8_t>{};
}

TEST(OccupancyRuleTest, ThresholdsAreStrictAsInMapServer) {
  // free_thresh 0.196: p = (255 - v) / 255 < 0.196 iff v >= 206; 205 gives p = 0.19608.
  EXPECT_THAT(Blocked({255, 206, 205, 128, 90, 89, 0}, OccupancyRule{}),
              ::testing::ElementsAre(0, 0, 1, 1, 1, 1, 1));
  OccupancyRule wide;
  wide.free_thresh = 0.6;
  wide.occupied_thresh = 0.9;
  // p < 0.6 iff v > 102: 103 free, 102 (p = 0.6) not.
  EXPECT_THAT(Blocked({103, 102}, wide), ::testing::ElementsAre(0, 1));
}

TEST(OccupancyRuleTest, UnknownBetweenThresholdsIsBlockedInEveryMode) {
  for (OccupancyMode mode : {OccupancyMode::kTrinary, OccupancyMode::kScale}) {
    OccupancyRule rule;
    rule.mode = mode;
    // 205 = map_saver's unknown (p 0.196..0.65), 150 a mid value, 0 occupied, 254 free.
    EXPECT_THAT(Blocked({254, 205, 150, 0}, rule), ::testing::ElementsAre(0, 1, 1, 1));
  }
}

TEST(OccupancyRuleTest, NegateSwapsBlackAndWhite) {
  OccupancyRule rule;
  rule.negate = true;
  // Negated: v' = 255 - v; free iff v' >= 206 iff v <= 49.
  EXPECT_THAT(Blocked({0, 49, 50, 255}, rule), ::testing::ElementsAre(0, 0, 1, 1));
}

TEST(OccupancyRuleTest, RawModeFreeOnlyAtZero) {
  OccupancyRule rule;
  rule.mode = OccupancyMode::kRaw;
  EXPECT_THAT(Blocked({0, 1, 100, 255}, rule), ::testing::ElementsAre(0, 1, 1, 1));
  rule.negate = true;
  EXPECT_THAT(Blocked({255, 0}, rule), ::testing::ElementsAre(0, 1));
}

TEST(OccupancyRuleTest, BadThresholdsAreRefused) {
  const RasterImage image{1, 1, 1, {255}};
  OccupancyRule rule;
  rule.free_thresh = 0.7;  // >= occupied 0.65
  EXPECT_THAT(BlockedCells(image, rule).status().message(), HasSubstr("free < occupied"));
  rule.free_thresh = -0.1;
  EXPECT_FALSE(BlockedCells(image, rule).ok());
}

TEST(GridFromImageTest, ImageTopRowIsTheMapsLargestY) {
  // 3 x 2, top-left black: that is cell (0, 1), the top row.
  absl::StatusOr<RasterImage> image = DecodePgm(Pgm(3, 2, {0, 254, 254, 254, 254, 254}), "t.pgm");
  ASSERT_TRUE(image.ok()) << image.status();
  absl::StatusOr<map::GridMap> grid = GridFromImage(*image, "t", 0.5, {}, {}, "t.pgm");
  ASSERT_TRUE(grid.ok()) << grid.status();
  EXPECT_TRUE(grid->IsBlocked(0, 1));
  EXPECT_FALSE(grid->IsBlocked(0, 0));
  EXPECT_EQ(grid->free_cells(), 5u);
}

TEST(GridFromImageTest, OriginPlacesEveryCell) {
  absl::StatusOr<RasterImage> image = DecodePgm(Pgm(4, 2, std::vector<uint8_t>(8, 254)), "o.pgm");
  ASSERT_TRUE(image.ok());
  absl::StatusOr<map::GridMap> grid =
      GridFromImage(*image, "o", 0.05, map::MapOrigin{-12.5, -7.3}, {}, "o.pgm");
  ASSERT_TRUE(grid.ok()) << grid.status();
  const map::GridFrame& f = grid->frame();
  EXPECT_DOUBLE_EQ(f.CellCenterX(0), -12.475);
  EXPECT_DOUBLE_EQ(f.CellCenterY(1), -7.3 + 0.075);
  EXPECT_DOUBLE_EQ(f.max_x_m(), -12.3);
  int col = -1, row = -1;
  EXPECT_TRUE(f.WorldToCell(-12.5, -7.3, &col, &row));
  EXPECT_EQ(col, 0);
  EXPECT_EQ(row, 0);
  EXPECT_TRUE(f.WorldToCell(-12.31, -7.21, &col, &row));
  EXPECT_EQ(col, 3);
  EXPECT_EQ(row, 1);
  EXPECT_FALSE(f.WorldToCell(-12.501, -7.2, &col, &row));  // west of the origin
  EXPECT_FALSE(f.WorldToCell(0.01, 0.01, &col, &row));     // (0, 0) is not in this map
}

TEST(GridFromImageTest, OriginBeyondTenKilometresIsRefused) {
  const RasterImage image{2, 2, 1, {254, 254, 254, 254}};
  EXPECT_THAT(GridFromImage(image, "far", 0.05, map::MapOrigin{4.0e5, 0.0}, {}, "far.pgm")
                  .status()
                  .message(),
              HasSubstr("origin"));
  EXPECT_FALSE(
      GridFromImage(image, "nan", 0.05, map::MapOrigin{std::nan(""), 0.0}, {}, "n.pgm").ok());
}

// The same obstacles shifted by an origin give the same clearances, free space and medial axis,
// shifted: every world <-> cell conversion uses the origin.
TEST(GridFromImageTest, ShiftedBundleEqualsUnshiftedOne) {
  std::vector<uint8_t> px(40 * 30, 254);
  for (int y = 8; y < 22; ++y) px[y * 40 + 20] = 0;  // a wall with gaps
  for (int x = 5; x < 12; ++x) px[15 * 40 + x] = 0;
  absl::StatusOr<RasterImage> image = DecodePgm(Pgm(40, 30, px), "s.pgm");
  ASSERT_TRUE(image.ok());
  const map::MapOrigin origin{-12.5, -7.3};
  auto build = [&](map::MapOrigin o) {
    absl::StatusOr<map::GridMap> g = GridFromImage(*image, "s", 0.1, o, {}, "s.pgm");
    EXPECT_TRUE(g.ok()) << g.status();
    bundle::BundleOptions options;
    options.radius_m = 0.25;
    return *bundle::Bundle::Build(*std::move(g), options);
  };
  const auto plain = build({}), shifted = build(origin);
  ASSERT_EQ(plain->medial_axis().node_count(), shifted->medial_axis().node_count());
  for (size_t i = 0; i < plain->medial_axis().node_count(); ++i) {
    EXPECT_NEAR(shifted->medial_axis().nodes()[i].x_m, plain->medial_axis().nodes()[i].x_m - 12.5,
                1e-5);
    EXPECT_NEAR(shifted->medial_axis().nodes()[i].y_m, plain->medial_axis().nodes()[i].y_m - 7.3,
                1e-5);
  }
  // Points off cell centres and borders (where the lower bound may switch cells on rounding).
  for (double x = 0.123; x < 4.0; x += 0.37) {
    for (double y = 0.077; y < 3.0; y += 0.29) {
      EXPECT_NEAR(shifted->collision().ClearanceLowerBound(x + origin.x_m, y + origin.y_m),
                  plain->collision().ClearanceLowerBound(x, y), 1e-9);
      EXPECT_EQ(shifted->free_space().LabelAt(x + origin.x_m, y + origin.y_m),
                plain->free_space().LabelAt(x, y));
      EXPECT_EQ(shifted->fields().Repulsive(x + origin.x_m, y + origin.y_m).x,
                plain->fields().Repulsive(x, y).x);
    }
  }
  EXPECT_FALSE(shifted->collision().IsPositionValid(1.0, 1.0)) << "outside the shifted map";
  const absl::StatusOr<double> a = plain->free_space().ShortestPathLengthM(0.5, 0.5, 3.5, 2.5);
  const absl::StatusOr<double> b =
      shifted->free_space().ShortestPathLengthM(-12.0, -6.8, -9.0, -4.8);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(*a, *b, 1e-9);
  EXPECT_TRUE(plain->fields().LineOfSight(3.0, 0.5, 3.0, 2.5));
  EXPECT_TRUE(shifted->fields().LineOfSight(-9.5, -6.8, -9.5, -4.8));
  EXPECT_FALSE(shifted->fields().LineOfSight(-10.45, -6.8, -10.45, -4.8)) << "through the wall";
  EXPECT_EQ(shifted->fields().LineOfSight(-12.0, -6.8, -9.0, -4.8),
            plain->fields().LineOfSight(0.5, 0.5, 3.5, 2.5));
  const auto goal = shifted->fields().ForGoal(-9.0, -4.8);
  ASSERT_TRUE(goal.ok()) << goal.status();
  const auto plain_goal = plain->fields().ForGoal(3.5, 2.5);
  ASSERT_TRUE(plain_goal.ok());
  const medial::Vec2 u = (*goal)->Attractive(-12.0, -6.8);
  const medial::Vec2 v = (*plain_goal)->Attractive(0.5, 0.5);
  EXPECT_NEAR(u.x, v.x, 1e-6);
  EXPECT_NEAR(u.y, v.y, 1e-6);

  // The origin survives the bundle file; an old bundle without it loads at (0, 0).
  v1::MapBundle proto;
  shifted->ToProto(&proto);
  EXPECT_EQ(proto.origin_x_m(), -12.5);
  auto loaded = bundle::Bundle::FromProto(proto, "s.lcmap");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ((*loaded)->map().origin(), origin);
  proto.clear_origin_x_m();
  proto.clear_origin_y_m();
  EXPECT_FALSE(proto.has_medial_axis() && false);
  auto old = bundle::Bundle::FromProto(proto, "old.lcmap");
  ASSERT_TRUE(old.ok());
  EXPECT_EQ((*old)->map().origin(), map::MapOrigin{});
}

TEST(PgmTest, P5AndP2DecodeTheSamePixels) {
  const std::string p2 = "P2\n# a comment\n3 2\n255\n0 128 255\n 10 20 30\n";
  absl::StatusOr<RasterImage> a = DecodePgm(p2, "a.pgm");
  absl::StatusOr<RasterImage> b = DecodePgm(Pgm(3, 2, {0, 128, 255, 10, 20, 30}), "b.pgm");
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(a->color_sum, b->color_sum);
  EXPECT_EQ(a->width, 3);
  EXPECT_EQ(a->height, 2);
}

TEST(PgmTest, MaxvalIsScaledTo255) {
  absl::StatusOr<RasterImage> image = DecodePgm("P2 3 1 15 0 7 15", "m.pgm");
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_THAT(image->color_sum, ::testing::ElementsAre(0, 119, 255));  // 7 * 255 / 15 = 119
}

TEST(PgmTest, MalformedImagesGetNamedErrors) {
  const auto error = [](const std::string& bytes) {
    return std::string(DecodePgm(bytes, "bad.pgm").status().message());
  };
  EXPECT_THAT(error("P6\n1 1\n255\n\x01\x02\x03"), HasSubstr("magic number"));
  EXPECT_THAT(error("P5\n4 x\n255\n"), HasSubstr("line 2: PGM header: height not a number"));
  EXPECT_THAT(error("P5\n4 4\n"), HasSubstr("maxval missing"));
  EXPECT_THAT(error("P5\n2 2\n65535\n"), HasSubstr("16-bit PGM is not supported"));
  EXPECT_THAT(error("P5\n0 2\n255\n"), HasSubstr("image size 0x2"));
  EXPECT_THAT(error(Pgm(4, 4, {1, 2, 3})), HasSubstr("truncated pixels: expected 16 bytes"));
  EXPECT_THAT(error("P2\n2 2\n255\n1 2\n3\n"), HasSubstr("truncated pixels"));
  EXPECT_THAT(error("P2\n2 1\n255\n1 2 3\n"), HasSubstr("more pixels than 2x1"));
  EXPECT_THAT(error("P2\n2 1\n100\n1 200\n"), HasSubstr("above maxval 100"));
  EXPECT_THAT(error(Pgm(1, 1, {200}, 100)), HasSubstr("above maxval 100"));
  EXPECT_THAT(error("P5\n99999 99999\n255\n"), HasSubstr("outside [1, 16384]"));
  for (const std::string& e : {error("P7"), error("")}) EXPECT_THAT(e, HasSubstr("bad.pgm: "));
}

TEST(PngTest, GrayAndColourImagesUseTheMeanOfTheColourChannels) {
  absl::StatusOr<RasterImage> gray = DecodePng(Png(3, 1, {0, 205, 254}, PNG_FORMAT_GRAY), "g.png");
  ASSERT_TRUE(gray.ok()) << gray.status();
  EXPECT_THAT(gray->color_sum, ::testing::ElementsAre(0, 205, 254));
  // RGBA: red (mean 85: occupied), yellow (170: unknown), near-white with alpha 0 (free: alpha
  // is ignored).
  absl::StatusOr<RasterImage> rgba = DecodePng(
      Png(3, 1, {255, 0, 0, 255, 255, 255, 0, 255, 250, 250, 250, 0}, PNG_FORMAT_RGBA), "c.png");
  ASSERT_TRUE(rgba.ok()) << rgba.status();
  EXPECT_EQ(rgba->color_channels, 3);
  absl::StatusOr<std::vector<uint8_t>> blocked = BlockedCells(*rgba, OccupancyRule{});
  ASSERT_TRUE(blocked.ok());
  EXPECT_THAT(*blocked, ::testing::ElementsAre(1, 1, 0));
}

TEST(PngTest, MalformedPngsGetNamedErrors) {
  std::string png = Png(8, 8, std::vector<uint8_t>(64, 254), PNG_FORMAT_GRAY);
  EXPECT_THAT(DecodePng(png.substr(0, 40), "cut.png").status().message(), HasSubstr("cut.png: "));
  EXPECT_FALSE(DecodePng(png.substr(0, 40), "cut.png").ok());
  EXPECT_THAT(DecodePng("not a png", "x.png").status().message(),
              HasSubstr("x.png: not a readable PNG image"));
  EXPECT_THAT(DecodePng(png, "big.png", 10).status().message(), HasSubstr("more than 10 pixels"));
}

TEST(RosYamlTest, ReadsEveryKey) {
  absl::StatusOr<RosMapYaml> y = ParseRosMapYaml(std::string(kYaml) + "mode: scale\n", "m.yaml");
  ASSERT_TRUE(y.ok()) << y.status();
  EXPECT_EQ(y->image, "room.pgm");
  EXPECT_EQ(y->resolution_m, 0.05);
  EXPECT_EQ(y->origin, (map::MapOrigin{-12.5, -7.3}));
  EXPECT_FALSE(y->rule.negate);
  EXPECT_EQ(y->rule.occupied_thresh, 0.65);
  EXPECT_EQ(y->rule.free_thresh, 0.196);
  EXPECT_EQ(y->rule.mode, OccupancyMode::kScale);
  absl::StatusOr<RosMapYaml> n = ParseRosMapYaml(
      "image: a.png\nresolution: 1\norigin: [0, 0, 0]\nnegate: true\n"
      "occupied_thresh: 1\nfree_thresh: 0\n",
      "n.yaml");
  ASSERT_TRUE(n.ok()) << n.status();
  EXPECT_TRUE(n->rule.negate);
  EXPECT_EQ(n->rule.mode, OccupancyMode::kTrinary);
}

// kYaml with the line starting with `key` replaced by `line` (removed when empty).
std::string With(const std::string& key, const std::string& line) {
  std::string out;
  std::string text = kYaml;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    const std::string l = text.substr(start, end - start);
    if (l.rfind(key + ":", 0) == 0) {
      if (!line.empty()) out += line + "\n";
    } else {
      out += l + "\n";
    }
    start = end + 1;
  }
  return out;
}

TEST(RosYamlTest, MalformedYamlGetsNamedErrors) {
  const auto error = [](const std::string& text) {
    return std::string(ParseRosMapYaml(text, "m.yaml").status().message());
  };
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    EXPECT_THAT(error(With(key, "")), HasSubstr(std::string("m.yaml: missing key '") + key + "'"));
  }
  EXPECT_THAT(error(With("resolution", "resolution: fine")),
              HasSubstr("m.yaml:2: resolution: not a number: 'fine'"));
  EXPECT_THAT(error(With("resolution", "resolution: .nan")), HasSubstr("resolution: not finite"));
  EXPECT_THAT(error(With("resolution", "resolution: 0")), HasSubstr("resolution: 0 is not > 0"));
  EXPECT_THAT(error(With("resolution", "resolution: -0.05")), HasSubstr("is not > 0"));
  EXPECT_THAT(error(With("origin", "origin: [1, 2]")),
              HasSubstr("m.yaml:3: origin: expected [x, y, yaw]"));
  EXPECT_THAT(error(With("origin", "origin: [1, 2, 0.5]")),
              HasSubstr("origin: yaw 0.5 rad is not 0: rotated maps are not supported"));
  EXPECT_THAT(error(With("origin", "origin: [1, x, 0]")), HasSubstr("origin: not a number"));
  EXPECT_THAT(error(With("negate", "negate: 2")), HasSubstr("m.yaml:4: negate: expected 0, 1"));
  EXPECT_THAT(error(With("occupied_thresh", "occupied_thresh: 1.5")),
              HasSubstr("m.yaml:5: occupied_thresh: 1.5 is outside [0, 1]"));
  EXPECT_THAT(error(With("free_thresh", "free_thresh: -0.1")),
              HasSubstr("free_thresh: -0.1 is outside [0, 1]"));
  EXPECT_THAT(error(With("free_thresh", "free_thresh: 0.65")),
              HasSubstr("free_thresh: 0.65 is not below occupied_thresh 0.65"));
  EXPECT_THAT(error(std::string(kYaml) + "mode: fancy\n"),
              HasSubstr("m.yaml:7: mode: expected trinary, scale or raw"));
  EXPECT_THAT(error("just text"), HasSubstr("m.yaml: not a YAML mapping"));
  EXPECT_THAT(error("image: [unclosed\n"), HasSubstr("m.yaml:"));
  EXPECT_THAT(error("image: [unclosed\n"), HasSubstr("YAML:"));
}

class MapFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lcplan_map_file_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

TEST_F(MapFileTest, FormatComesFromTheExtension) {
  EXPECT_EQ(*FormatOfPath("a/b.map"), MapFormat::kMovingAi);
  EXPECT_EQ(*FormatOfPath("b.YAML"), MapFormat::kRosYaml);
  EXPECT_EQ(*FormatOfPath("b.yml"), MapFormat::kRosYaml);
  EXPECT_EQ(*FormatOfPath("b.Png"), MapFormat::kPng);
  EXPECT_EQ(*FormatOfPath("b.pgm"), MapFormat::kPgm);
  EXPECT_THAT(FormatOfPath("floor.bmp").status().message(),
              HasSubstr("floor.bmp: unknown map format '.bmp' (known: .map"));
}

TEST_F(MapFileTest, RosMapLoadsWithItsOriginAndImageRelativeToTheYaml) {
  fs::create_directories(dir_ / "img");
  Write("img/room.pgm", Pgm(4, 3, {0, 254, 254, 254, 254, 205, 254, 254, 254, 254, 254, 254}));
  const std::string yaml = Write("room.yaml", With("image", "image: img/room.pgm"));
  absl::StatusOr<LoadedMap> m = LoadMapFile(yaml, {});
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ(m->format, MapFormat::kRosYaml);
  EXPECT_EQ(m->map.name(), "room");
  EXPECT_EQ(m->map.origin(), (map::MapOrigin{-12.5, -7.3}));
  EXPECT_EQ(m->map.resolution_m(), 0.05);
  EXPECT_TRUE(m->map.IsBlocked(0, 2));  // the top-left pixel
  EXPECT_TRUE(m->map.IsBlocked(1, 1));  // 205: unknown
  EXPECT_EQ(m->map.free_cells(), 10u);
  ASSERT_EQ(m->files.size(), 2u);
  EXPECT_EQ(m->bytes.size(), fs::file_size(yaml) + fs::file_size(dir_ / "img/room.pgm"));
}

TEST_F(MapFileTest, MissingImageAndWrongOptionsAreNamed) {
  const std::string yaml = Write("room.yaml", kYaml);
  absl::StatusOr<LoadedMap> m = LoadMapFile(yaml, {});
  EXPECT_EQ(m.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(m.status().message(), HasSubstr("room.yaml: image: "));
  EXPECT_THAT(m.status().message(), HasSubstr("room.pgm"));
  LoadOptions with_resolution;
  with_resolution.resolution_m = 0.1;
  EXPECT_THAT(LoadMapFile(yaml, with_resolution).status().message(),
              HasSubstr("gives its resolution and origin"));
  const std::string png = Write("plain.png", Png(2, 2, {0, 254, 254, 254}, PNG_FORMAT_GRAY));
  EXPECT_THAT(LoadMapFile(png, {}).status().message(), HasSubstr("needs a resolution"));
  // A PGM named .png: the PNG decoder says so.
  const std::string fake = Write("fake.png", Pgm(1, 1, {254}));
  with_resolution.origin = {1.0, 2.0};
  EXPECT_THAT(LoadMapFile(fake, with_resolution).status().message(),
              HasSubstr("fake.png: not a readable PNG image"));
  absl::StatusOr<LoadedMap> plain = LoadMapFile(png, with_resolution);
  ASSERT_TRUE(plain.ok()) << plain.status();
  EXPECT_EQ(plain->map.origin(), (map::MapOrigin{1.0, 2.0}));
  EXPECT_TRUE(plain->map.IsBlocked(0, 1));
  const std::string movingai = Write("m.map", "type octile\nheight 1\nwidth 2\nmap\n.@\n");
  EXPECT_THAT(LoadMapFile(movingai, with_resolution).status().message(),
              HasSubstr("lies at the origin (0, 0)"));
  absl::StatusOr<LoadedMap> ma = LoadMapFile(movingai, {});
  ASSERT_TRUE(ma.ok());
  EXPECT_EQ(ma->map.resolution_m(), map::kDefaultResolutionM);
  EXPECT_EQ(ma->map.origin(), map::MapOrigin{});
}

}  // namespace
}  // namespace lcplan::mapfile
