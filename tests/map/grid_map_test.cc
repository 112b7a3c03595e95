#include "lcplan/map/grid_map.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace lcplan::map {
namespace {

using ::testing::HasSubstr;

constexpr char kSmall[] = "type octile\nheight 3\nwidth 4\nmap\n@...\n.G@S\nOTW.";

TEST(ParseMovingAiMapTest, ParsesRowsBottomUp) {
  absl::StatusOr<GridMap> m = ParseMovingAiMap(kSmall, "dir/small.map", 0.5);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ(m->name(), "small");
  EXPECT_EQ(m->width(), 4);
  EXPECT_EQ(m->height(), 3);
  EXPECT_DOUBLE_EQ(m->resolution_m(), 0.5);
  // The file's last line "OTW." is row 0.
  EXPECT_TRUE(m->IsBlocked(0, 0));
  EXPECT_TRUE(m->IsBlocked(1, 0));
  EXPECT_TRUE(m->IsBlocked(2, 0));
  EXPECT_FALSE(m->IsBlocked(3, 0));
  EXPECT_FALSE(m->IsBlocked(0, 1));
  EXPECT_FALSE(m->IsBlocked(1, 1));  // G
  EXPECT_TRUE(m->IsBlocked(2, 1));
  EXPECT_FALSE(m->IsBlocked(3, 1));  // S
  EXPECT_TRUE(m->IsBlocked(0, 2));   // first line "@..."
  EXPECT_FALSE(m->IsBlocked(3, 2));
  EXPECT_TRUE(m->IsBlocked(-1, 0));
  EXPECT_TRUE(m->IsBlocked(4, 0));
  EXPECT_EQ(m->free_cells(), 7u);
}

TEST(ParseMovingAiMapTest, AcceptsBothNewlineEndingsAndCrLf) {
  const std::string base = kSmall;
  for (const std::string& text : {base, base + "\n", base + "\n\n",
                                  std::string("type octile\r\nheight 3\r\nwidth 4\r\nmap\r\n"
                                              "@...\r\n.G@S\r\nOTW.\r\n")}) {
    absl::StatusOr<GridMap> m = ParseMovingAiMap(text, "small.map");
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(m->occupancy(), ParseMovingAiMap(kSmall, "small.map")->occupancy());
  }
}

TEST(ParseMovingAiMapTest, WorldCellConversion) {
  absl::StatusOr<GridMap> m = ParseMovingAiMap(kSmall, "small.map", 0.1);
  ASSERT_TRUE(m.ok());
  int c = -1, r = -1;
  ASSERT_TRUE(m->WorldToCell(0.35, 0.05, &c, &r));
  EXPECT_EQ(c, 3);
  EXPECT_EQ(r, 0);
  EXPECT_FALSE(m->WorldToCell(0.4, 0.0, &c, &r));
  EXPECT_FALSE(m->WorldToCell(-0.01, 0.1, &c, &r));
  EXPECT_FALSE(m->WorldToCell(std::nan(""), 0.1, &c, &r));
  EXPECT_DOUBLE_EQ(m->CellCenterX(3), 0.35);
  EXPECT_DOUBLE_EQ(m->CellCenterY(2), 0.25);
}

struct BadMap {
  const char* text;
  const char* message;
};

TEST(ParseMovingAiMapTest, MalformedFilesGiveClearErrors) {
  const BadMap cases[] = {
      {"", "bad.map:1: bad header: missing 'map' line"},
      {"type octile\nheight 2\nwidth 2\n", "bad.map:4: bad header: missing 'map' line"},
      {"type octile\nheight x\nwidth 2\nmap\n..\n..",
       "bad.map:2: bad header: 'height' needs an integer, got 'x'"},
      {"type octile\nheight 2\nwidth 0\nmap\n",
       "bad.map:3: bad header: width 0 is outside [1, 16384]"},
      {"type octile\nheight 16385\nwidth 2\nmap\n",
       "bad.map:2: bad header: height 16385 is outside [1, 16384]"},
      {"type octile\nheight -3\nwidth 2\nmap\n", "bad.map:2: bad header: height -3 is outside"},
      {"type octile\nwidth 2\nmap\n..\n",
       "bad.map:3: bad header: 'type', 'height' and 'width' must come before 'map'"},
      {"type octile\nheight 2\nwidth 2\nfoo bar\nmap\n",
       "bad.map:4: bad header: unexpected line 'foo bar'"},
      {"type octile\nheight 2\nwidth 3\nmap\n...\n..",
       "bad.map:6: wrong row length: expected 3, got 2"},
      {"type octile\nheight 2\nwidth 3\nmap\n....\n...",
       "bad.map:5: wrong row length: expected 3, got 4"},
      {"type octile\nheight 2\nwidth 3\nmap\n...\n.x.",
       "bad.map:6: illegal character 'x' at column 2"},
      {"type octile\nheight 2\nwidth 3\nmap\n..\t\n...",
       "bad.map:5: illegal character byte 0x9 at column 3"},
      {"type octile\nheight 3\nwidth 3\nmap\n...\n...",
       "bad.map:7: too few rows: expected 3, got 2"},
      {"type octile\nheight 1\nwidth 3\nmap\n...\n...", "bad.map:6: too many rows: expected 1"},
  };
  for (const BadMap& c : cases) {
    absl::StatusOr<GridMap> m = ParseMovingAiMap(c.text, "bad.map");
    ASSERT_FALSE(m.ok()) << c.text;
    EXPECT_EQ(m.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(m.status().message()), HasSubstr(c.message)) << c.text;
  }
}

TEST(LoadMovingAiMapTest, ShippedMapsLoad) {
  for (const char* name : {"Berlin_0_256", "Boston_0_256", "London_0_256", "Berlin_1_512"}) {
    const std::string path = std::string(LCPLAN_SOURCE_DIR) + "/data/maps/" + name + ".map";
    absl::StatusOr<GridMap> m = LoadMovingAiMap(path);
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(m->name(), name);
    EXPECT_GT(m->free_cells(), m->cell_count() / 2);
  }
  absl::StatusOr<GridMap> missing = LoadMovingAiMap("/nonexistent/x.map");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("/nonexistent/x.map"));
}

TEST(ScenariosTest, ParsesAndConvertsToWorldFrame) {
  const char text[] =
      "version 1\n0\tsmall.map\t4\t3\t3\t0\t1\t2\t2.41421356\n1 small.map 4 3 0 1 3 1 3\n";
  absl::StatusOr<std::vector<ScenarioEntry>> s = ParseScenarios(text, "small.scen", 0.1);
  ASSERT_TRUE(s.ok()) << s.status();
  ASSERT_EQ(s->size(), 2u);
  const ScenarioEntry& e = (*s)[0];
  EXPECT_EQ(e.map_file, "small.map");
  EXPECT_EQ(e.start_col, 3);
  EXPECT_EQ(e.start_row, 2);  // y = 0 is the top row
  EXPECT_EQ(e.goal_col, 1);
  EXPECT_EQ(e.goal_row, 0);
  EXPECT_NEAR(e.start_x_m, 0.35, 1e-12);
  EXPECT_NEAR(e.start_y_m, 0.25, 1e-12);
  EXPECT_NEAR(e.goal_x_m, 0.15, 1e-12);
  EXPECT_NEAR(e.goal_y_m, 0.05, 1e-12);
  EXPECT_NEAR(e.optimal_length_m, 0.241421356, 1e-9);
  EXPECT_EQ((*s)[1].bucket, 1);
}

TEST(ScenariosTest, MalformedLinesNameTheLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"version 1\n0 a.map 4 3 1 1 1\n", "s.scen:2: expected 9 fields, got 7"},
      {"version 1\n0 a.map 4 3 1 q 1 1 2\n", "s.scen:2: field 6 is not an integer: 'q'"},
      {"version 1\n0 a.map 4 3 4 0 1 1 2\n", "s.scen:2: coordinate 4 outside the 4x3 map"},
      {"version 1\n0 a.map 4 3 1 1 1 1 nan\n", "s.scen:2: bad optimal length 'nan'"},
  };
  for (const auto& [text, message] : cases) {
    absl::StatusOr<std::vector<ScenarioEntry>> s = ParseScenarios(text, "s.scen");
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_THAT(std::string(s.status().message()), HasSubstr(message));
  }
}

TEST(ScenariosTest, ShippedScenariosMatchTheirMaps) {
  const std::string dir = std::string(LCPLAN_SOURCE_DIR) + "/data/maps/";
  absl::StatusOr<GridMap> m = LoadMovingAiMap(dir + "Berlin_1_512.map");
  absl::StatusOr<std::vector<ScenarioEntry>> s = LoadScenarios(dir + "Berlin_1_512.map.scen");
  ASSERT_TRUE(m.ok() && s.ok());
  ASSERT_GT(s->size(), 1000u);
  for (const ScenarioEntry& e : *s) {
    ASSERT_EQ(e.map_file, "Berlin_1_512.map");
    EXPECT_FALSE(m->IsBlocked(e.start_col, e.start_row));
    EXPECT_FALSE(m->IsBlocked(e.goal_col, e.goal_row));
  }
}

}  // namespace
}  // namespace lcplan::map
