// The client's reading of the request's world (client/scene.h): obstacle files in YAML and JSON,
// every bad case by name, the occupancy-patch reader, obstacle motion, and the conversion of all
// of it into the independent checker's types (client/plan_check.h).
#include "client/scene.h"

#include <filesystem>
#include <fstream>
#include <string>

#include "client/plan_check.h"
#include "gtest/gtest.h"

namespace lcplan::client {
namespace {

namespace fs = std::filesystem;

constexpr const char* kGoodYaml = R"(
safety_margin_m: 0.25
obstacles:
  - id: kiosk
    disc: {x_m: 10, y_m: 20.5, radius_m: 0.8}
  - polygon:
      vertices: [{x_m: 1, y_m: 1}, {x_m: 3, y_m: 1}, {x_m: 3, y_m: 2}, {x_m: 1, y_m: 2}]
  - id: walker
    disc: {x_m: 5, y_m: 5, radius_m: 0.3}
    velocity: {vx_mps: 1.25, vy_mps: -0.5}
  - id: "007"
    disc: {x_m: 5, y_m: 6, radius_m: 0.3}
    path: {points: [{t_s: -1, x_m: 5, y_m: 6}, {t_s: 4, x_m: 9, y_m: 6}]}
)";

constexpr const char* kGoodJson = R"({
  "safety_margin_m": 0.25,
  "obstacles": [
    {"id": "kiosk", "disc": {"x_m": 10, "y_m": 20.5, "radius_m": 0.8}},
    {"polygon": {"vertices": [{"x_m": 1, "y_m": 1}, {"x_m": 3, "y_m": 1}, {"x_m": 3, "y_m": 2},
                              {"x_m": 1, "y_m": 2}]}},
    {"id": "walker", "disc": {"x_m": 5, "y_m": 5, "radius_m": 0.3},
     "velocity": {"vx_mps": 1.25, "vy_mps": -0.5}},
    {"id": "007", "disc": {"x_m": 5, "y_m": 6, "radius_m": 0.3},
     "path": {"points": [{"t_s": -1, "x_m": 5, "y_m": 6}, {"t_s": 4, "x_m": 9, "y_m": 6}]}}
  ]
})";

TEST(ObstacleFile, YamlHoldsEveryKindOfObstacle) {
  v1::PlanRequest r;
  r.set_map("Berlin_1_512");
  std::string error;
  ASSERT_TRUE(ParseObstacles(kGoodYaml, ObstacleFileFormat::kYaml, "o.yaml", &r, &error)) << error;
  EXPECT_EQ(r.map(), "Berlin_1_512");  // the rest of the request is kept
  EXPECT_DOUBLE_EQ(r.safety_margin_m(), 0.25);
  ASSERT_EQ(r.obstacles_size(), 4);
  EXPECT_EQ(r.obstacles(0).id(), "kiosk");
  EXPECT_DOUBLE_EQ(r.obstacles(0).disc().y_m(), 20.5);
  EXPECT_DOUBLE_EQ(r.obstacles(0).disc().radius_m(), 0.8);
  EXPECT_FALSE(r.obstacles(0).has_velocity() || r.obstacles(0).has_path());
  EXPECT_EQ(r.obstacles(1).polygon().vertices_size(), 4);
  EXPECT_DOUBLE_EQ(r.obstacles(2).velocity().vx_mps(), 1.25);
  EXPECT_DOUBLE_EQ(r.obstacles(2).velocity().vy_mps(), -0.5);
  EXPECT_EQ(r.obstacles(3).id(), "007");  // quoted: a string, not the number 7
  ASSERT_EQ(r.obstacles(3).path().points_size(), 2);
  EXPECT_DOUBLE_EQ(r.obstacles(3).path().points(0).t_s(), -1.0);
}

TEST(ObstacleFile, JsonGivesTheSameRequestAsYaml) {
  v1::PlanRequest from_yaml, from_json;
  std::string error;
  ASSERT_TRUE(ParseObstacles(kGoodYaml, ObstacleFileFormat::kYaml, "o.yaml", &from_yaml, &error))
      << error;
  ASSERT_TRUE(ParseObstacles(kGoodJson, ObstacleFileFormat::kJson, "o.json", &from_json, &error))
      << error;
  EXPECT_EQ(from_yaml.SerializeAsString(), from_json.SerializeAsString());
}

TEST(ObstacleFile, ReplacesEarlierObstacles) {
  v1::PlanRequest r;
  r.add_obstacles()->mutable_disc()->set_radius_m(1);
  std::string error;
  ASSERT_TRUE(ParseObstacles("obstacles: []", ObstacleFileFormat::kYaml, "o.yaml", &r, &error));
  EXPECT_EQ(r.obstacles_size(), 0);
}

struct BadCase {
  const char* name;
  ObstacleFileFormat format;
  const char* text;
  const char* expected;  // a part of the error message
};

std::ostream& operator<<(std::ostream& out, const BadCase& c) { return out << c.name; }

class BadObstacleFile : public ::testing::TestWithParam<BadCase> {};

constexpr auto kYaml = ObstacleFileFormat::kYaml;
constexpr auto kJson = ObstacleFileFormat::kJson;

const BadCase kBadCases[] = {
    {"UnknownTopLevelKey", kYaml, "map: Berlin\nobstacles: []", "unknown key \"map\""},
    {"UnknownFieldInObstacle", kYaml, "obstacles: [{disc: {x_m: 1, y_m: 1, radius: 1}}]", "radius"},
    {"UnknownFieldInJson", kJson, R"({"obstacles": [{"disk": {}}]})", "disk"},
    {"YamlSyntax", kYaml, "obstacles: [{disc: {x_m: 1}\n", "line "},
    {"JsonSyntax", kJson, R"({"obstacles": [)", "not valid JSON"},
    {"NotAMapping", kYaml, "- disc: {x_m: 1}", "expected a mapping"},
    {"ObstaclesNotAList", kYaml, "obstacles: {disc: {x_m: 1}}", "obstacles: expected a list"},
    {"NoObstaclesKey", kYaml, "safety_margin_m: 1", "obstacles: expected a list"},
    {"DuplicateKey", kYaml, "obstacles: [{disc: {x_m: 1, x_m: 2, radius_m: 1}}]",
     "duplicate key obstacles[0].disc.x_m"},
    {"TwoShapes", kYaml, "obstacles: [{disc: {radius_m: 1}, polygon: {vertices: []}}]",
     "obstacles[0]: both disc and polygon"},
    {"TwoMotions", kYaml,
     "obstacles: [{disc: {radius_m: 1}, velocity: {}, path: {points: [{t_s: 0}]}}]",
     "obstacles[0]: both velocity and path"},
    {"NoShape", kYaml, "obstacles: [{id: a}]", "obstacles[0]: no shape"},
    {"ZeroRadius", kYaml, "obstacles: [{disc: {x_m: 1, y_m: 1, radius_m: 0}}]",
     "obstacles[0].disc.radius_m: 0 is not a finite number > 0"},
    {"NegativeRadius", kJson, R"({"obstacles": [{"disc": {"radius_m": -1}}]})",
     "obstacles[0].disc.radius_m"},
    {"NanInYaml", kYaml, "obstacles: [{disc: {x_m: .nan, y_m: 1, radius_m: 1}}]",
     "obstacles[0].disc.x_m: nan is not a finite number"},
    {"InfinityInJson", kJson,
     R"({"obstacles": [{"disc": {"radius_m": 1}, "velocity": {"vy_mps": "-Infinity"}}]})",
     "obstacles[0].velocity.vy_mps: -inf is not a finite number"},
    {"NotANumber", kYaml, "obstacles: [{disc: {x_m: abc, radius_m: 1}}]", "x_m"},
    {"PolygonTwoVertices", kYaml,
     "obstacles: [{polygon: {vertices: [{x_m: 0, y_m: 0}, {x_m: 1, y_m: 0}]}}]",
     "obstacles[0].polygon.vertices: 2 vertices"},
    {"PolygonSelfIntersecting", kYaml,
     "obstacles: [{polygon: {vertices: [{x_m: 0, y_m: 0}, {x_m: 1, y_m: 1}, {x_m: 1, y_m: 0}, "
     "{x_m: 0, y_m: 1}]}}]",
     "meets edge 2-3 (not a simple polygon)"},
    {"PolygonRepeatedVertex", kYaml,
     "obstacles: [{polygon: {vertices: [{x_m: 0, y_m: 0}, {x_m: 0, y_m: 0}, {x_m: 1, y_m: 0}, "
     "{x_m: 0, y_m: 1}]}}]",
     "edge 0-1 has length 0"},
    {"PolygonCollinear", kYaml,
     "obstacles: [{polygon: {vertices: [{x_m: 0, y_m: 0}, {x_m: 1, y_m: 0}, {x_m: 2, y_m: 0}]}}]",
     "not a simple polygon"},
    {"PolygonVertexNan", kYaml,
     "obstacles: [{polygon: {vertices: [{x_m: 0, y_m: 0}, {x_m: 1, y_m: .inf}, {x_m: 0, y_m: "
     "1}]}}]",
     "obstacles[0].polygon.vertices[1].y_m"},
    {"PathEmpty", kYaml, "obstacles: [{disc: {radius_m: 1}, path: {points: []}}]",
     "obstacles[0].path.points: 0 points"},
    {"PathTimesNotIncreasing", kYaml,
     "obstacles:\n  - disc: {radius_m: 1}\n  - disc: {radius_m: 1}\n    path: {points: [{t_s: 0}, "
     "{t_s: 2}, {t_s: 2}]}",
     "obstacles[1].path.points[2].t_s: 2 is not after the previous point's 2"},
    {"PathTooFast", kYaml,
     "obstacles: [{disc: {radius_m: 1}, path: {points: [{t_s: 0}, {t_s: 1, x_m: 51}]}}]",
     "obstacles[0].path.points[1]: the segment to it moves at 51 m/s"},
    {"PathTimeNan", kYaml, "obstacles: [{disc: {radius_m: 1}, path: {points: [{t_s: .nan}]}}]",
     "obstacles[0].path.points[0].t_s"},
    {"BadIdCharacter", kYaml, "obstacles: [{id: 'a b', disc: {radius_m: 1}}]",
     "obstacles[0].id: \"a b\" has a character outside"},
    {"IdTooLong", kYaml,
     "obstacles: [{id: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa, disc: "
     "{radius_m: 1}}]",
     "obstacles[0].id: 65 characters"},
    {"NegativeMargin", kYaml, "safety_margin_m: -0.1\nobstacles: []",
     "safety_margin_m: -0.1 is not in [0, 5]"},
    {"MarginTooLarge", kJson, R"({"safety_margin_m": 6, "obstacles": []})",
     "safety_margin_m: 6 is not in [0, 5]"},
};

TEST_P(BadObstacleFile, IsAnErrorNamingTheFileAndTheProblem) {
  const BadCase& c = GetParam();
  v1::PlanRequest r;
  r.add_obstacles()->mutable_disc()->set_radius_m(7);
  std::string error;
  EXPECT_FALSE(ParseObstacles(c.text, c.format, "bad.file", &r, &error));
  EXPECT_EQ(error.rfind("bad.file: ", 0), 0u) << error;
  EXPECT_NE(error.find(c.expected), std::string::npos) << error;
  // Nothing of a bad file reaches the request.
  ASSERT_EQ(r.obstacles_size(), 1);
  EXPECT_EQ(r.obstacles(0).disc().radius_m(), 7);
}

INSTANTIATE_TEST_SUITE_P(EveryCase, BadObstacleFile, ::testing::ValuesIn(kBadCases),
                         [](const auto& info) { return std::string(info.param.name); });

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("lcplan_scene_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  fs::path dir_;
};

using ObstacleFileOnDisk = TempDir;

TEST_F(ObstacleFileOnDisk, FormatByExtensionAndErrorsNameThePath) {
  v1::PlanRequest r;
  std::string error;
  ASSERT_TRUE(LoadObstaclesFile(Write("o.yml", kGoodYaml), &r, &error)) << error;
  EXPECT_EQ(r.obstacles_size(), 4);
  ASSERT_TRUE(LoadObstaclesFile(Write("o.JSON", kGoodJson), &r, &error)) << error;
  EXPECT_EQ(r.obstacles_size(), 4);
  const std::string txt = Write("o.txt", kGoodYaml);
  EXPECT_FALSE(LoadObstaclesFile(txt, &r, &error));
  EXPECT_NE(error.find(txt + ": an obstacle file is .yaml, .yml or .json"), std::string::npos);
  const std::string missing = (dir_ / "missing.yaml").string();
  EXPECT_FALSE(LoadObstaclesFile(missing, &r, &error));
  EXPECT_EQ(error, missing + ": cannot read");
}

TEST(ObstacleFile, ShippedExampleIsValid) {
  v1::PlanRequest r;
  std::string error;
  ASSERT_TRUE(AddSceneFiles(LCPLAN_SOURCE_DIR "/examples/obstacles/berlin_people.yaml",
                            LCPLAN_SOURCE_DIR "/examples/occupancy/berlin_patch.yaml", &r, &error))
      << error;
  int moving = 0;
  for (const v1::Obstacle& o : r.obstacles()) moving += IsMoving(o) ? 1 : 0;
  EXPECT_EQ(r.obstacles_size(), 4);
  EXPECT_EQ(moving, 2);
  EXPECT_GT(r.occupancy().width() * r.occupancy().height(), 0u);
}

// A PGM (P5) of w x h pixels, top row first.
std::string Pgm(int w, int h, const std::vector<uint8_t>& pixels) {
  return "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n" +
         std::string(pixels.begin(), pixels.end());
}

using OccupancyFile = TempDir;

TEST_F(OccupancyFile, TrinaryValuesRowsFromTheBottomOriginAndResolution) {
  // Top row: occupied, free, unknown; bottom row: free, free, occupied.
  Write("p.pgm", Pgm(3, 2, {0, 254, 205, 254, 254, 0}));
  const std::string yaml = Write("p.yaml",
                                 "image: p.pgm\nresolution: 0.05\norigin: [1.5, -2.0, 0.0]\n"
                                 "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  v1::OccupancyGrid g;
  std::string error;
  ASSERT_TRUE(LoadOccupancyFile(yaml, &g, &error)) << error;
  EXPECT_EQ(g.width(), 3u);
  EXPECT_EQ(g.height(), 2u);
  EXPECT_DOUBLE_EQ(g.resolution_m(), 0.05);
  EXPECT_DOUBLE_EQ(g.origin_x_m(), 1.5);
  EXPECT_DOUBLE_EQ(g.origin_y_m(), -2.0);
  EXPECT_EQ(g.occupied_threshold(), 0u);
  const std::string expected{0, 0, 100, 100, 0, -1};  // row 0 (the image's bottom) first
  EXPECT_EQ(g.data(), expected);
}

TEST_F(OccupancyFile, NegateInvertsThePixels) {
  Write("p.pgm", Pgm(2, 1, {0, 255}));
  const std::string yaml = Write("p.yaml",
                                 "image: p.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n"
                                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  v1::OccupancyGrid g;
  std::string error;
  ASSERT_TRUE(LoadOccupancyFile(yaml, &g, &error)) << error;
  EXPECT_EQ(g.data(), (std::string{0, 100}));
}

TEST_F(OccupancyFile, BadFilesAreErrorsNamingTheFile) {
  v1::OccupancyGrid g;
  std::string error;
  const std::string no_image = Write("a.yaml",
                                     "image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_FALSE(LoadOccupancyFile(no_image, &g, &error));
  EXPECT_NE(error.find(no_image), std::string::npos) << error;
  EXPECT_NE(error.find("none.pgm"), std::string::npos) << error;

  Write("p.pgm", Pgm(1, 1, {0}));
  const std::string scale = Write("b.yaml",
                                  "image: p.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                  "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n");
  EXPECT_FALSE(LoadOccupancyFile(scale, &g, &error));
  EXPECT_NE(error.find(scale + ": mode"), std::string::npos) << error;

  const std::string bad_res = Write("c.yaml",
                                    "image: p.pgm\nresolution: -1\norigin: [0, 0, 0]\nnegate: 0\n"
                                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_FALSE(LoadOccupancyFile(bad_res, &g, &error));
  EXPECT_NE(error.find("resolution"), std::string::npos) << error;

  Write("t.pgm", "P5\n2 2\n255\n\x01");
  const std::string truncated = Write("d.yaml",
                                      "image: t.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                      "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_FALSE(LoadOccupancyFile(truncated, &g, &error));
  EXPECT_NE(error.find(truncated), std::string::npos) << error;
}

TEST(ObstacleMotion, TimedPathIsHeldBeforeAndAfterAndLinearBetween) {
  v1::Obstacle o;
  o.mutable_disc()->set_radius_m(0.3);
  for (auto [t, x, y] : {std::tuple{1.0, 2.0, 3.0}, {3.0, 6.0, 3.0}, {4.0, 6.0, 5.0}}) {
    v1::TimedPoint* p = o.mutable_path()->add_points();
    p->set_t_s(t);
    p->set_x_m(x);
    p->set_y_m(y);
  }
  const auto at = [&](double t) {
    const Offset off = ObstacleOffsetAt(o, t);
    return std::pair{off.dx_m, off.dy_m};
  };
  EXPECT_EQ(at(-5.0), (std::pair{0.0, 0.0}));  // held at the first point
  EXPECT_EQ(at(1.0), (std::pair{0.0, 0.0}));
  EXPECT_EQ(at(2.0), (std::pair{2.0, 0.0}));
  EXPECT_EQ(at(3.5), (std::pair{4.0, 1.0}));
  EXPECT_EQ(at(4.0), (std::pair{4.0, 2.0}));
  EXPECT_EQ(at(100.0), (std::pair{4.0, 2.0}));  // held at the last point
  EXPECT_TRUE(IsMoving(o));
  v1::Obstacle v;
  v.mutable_velocity()->set_vx_mps(0.5);
  v.mutable_velocity()->set_vy_mps(-1.0);
  EXPECT_EQ(ObstacleOffsetAt(v, 4.0).dx_m, 2.0);
  EXPECT_EQ(ObstacleOffsetAt(v, 4.0).dy_m, -4.0);
  v.mutable_velocity()->Clear();
  EXPECT_FALSE(IsMoving(v));
}

TEST(PlanCheckConversion, PatchBlocksUnknownAndAtTheThreshold) {
  v1::OccupancyGrid g;
  g.set_width(5);
  g.set_height(1);
  g.set_resolution_m(0.5);
  g.set_origin_x_m(1.0);
  g.set_data(std::string{0, 64, 65, 100, -1});
  std::optional<check::Grid> patch = CheckPatchOf(g);
  ASSERT_TRUE(patch.has_value());
  EXPECT_EQ(patch->blocked, (std::vector<uint8_t>{0, 0, 1, 1, 1}));  // default threshold 65
  EXPECT_DOUBLE_EQ(patch->origin_x_m, 1.0);
  EXPECT_DOUBLE_EQ(patch->resolution_m, 0.5);
  g.set_occupied_threshold(100);
  EXPECT_EQ(CheckPatchOf(g)->blocked, (std::vector<uint8_t>{0, 0, 0, 1, 1}));
  g.set_data("short");
  g.set_width(6);
  EXPECT_FALSE(CheckPatchOf(g).has_value());
}

TEST(PlanCheckConversion, GoalDefaultsAndObstacles) {
  v1::PlanRequest r;
  std::string error;
  ASSERT_TRUE(ParseObstacles(kGoodYaml, ObstacleFileFormat::kYaml, "o.yaml", &r, &error));
  r.mutable_start()->add_values(1.0);
  r.mutable_goal()->set_x_m(4.0);
  check::Request c = CheckRequestOf(r, /*with_goal=*/true);
  EXPECT_EQ(c.start, std::vector<double>{1.0});
  ASSERT_TRUE(c.goal.has_value());
  EXPECT_DOUBLE_EQ(c.goal->tolerance_m, 0.5);
  EXPECT_FALSE(c.goal->theta_rad.has_value());
  EXPECT_FALSE(c.goal->wheel_speed_tolerance_mps.has_value());
  EXPECT_DOUBLE_EQ(c.safety_margin_m, 0.25);
  ASSERT_EQ(c.obstacles.size(), 4u);
  EXPECT_EQ(c.obstacles[1].shape, check::Obstacle::Shape::kPolygon);
  EXPECT_EQ(c.obstacles[2].motion, check::Obstacle::Motion::kVelocity);
  EXPECT_EQ(c.obstacles[3].motion, check::Obstacle::Motion::kPath);
  EXPECT_EQ(c.obstacles[3].path.size(), 2u);
  EXPECT_FALSE(c.patch.has_value());
  r.mutable_goal()->set_theta_rad(0.5);
  r.mutable_goal()->set_wheel_speed_tolerance_mps(0.05);
  c = CheckRequestOf(r, true);
  EXPECT_DOUBLE_EQ(*c.goal->theta_rad, 0.5);
  EXPECT_NEAR(c.goal->heading_tolerance_rad, 3.14159265358979 / 6, 1e-12);
  EXPECT_DOUBLE_EQ(*c.goal->wheel_speed_tolerance_mps, 0.05);
  EXPECT_FALSE(CheckRequestOf(r, /*with_goal=*/false).goal.has_value());
}

}  // namespace
}  // namespace lcplan::client
