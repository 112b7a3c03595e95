// `lcplan drive` end to end against an in-process server on 127.0.0.1 (Berlin_1_512, each
// shipped robot): a short street with a person crossing it and a kiosk; the robot arrives, the
// independent continuous check of the driven path against the TRUE tracks finds no collision,
// and the animation is well-formed XML with moving elements.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "absl/strings/str_format.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/support/loopback_server.h"

namespace lcplan::client {
namespace {

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int RunShell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A 7 m drive east along a Berlin street; a kiosk stands on the straight line (a robot that does
// not see it runs into it) and a person crosses the line at x = 33 m. Positions checked against the
// map's free cells.
std::string ScenarioText(const std::string& model) {
  const std::string start =
      model == "second_order" ? "[29.0, 44.5, 0.0, 0.0, 0.0]" : "[29.0, 44.5, 0.0]";
  return "map: Berlin_1_512\nmodel: " + model + "\nstart: " + start +
         "\ngoal: {x_m: 36.0, y_m: 44.5, tolerance_m: 0.5}\n"
         "replan_period_s: 0.5\nbudget_ms: 200\ndeadline_ms: 1500\nduration_limit_s: 60\n"
         "safety_margin_m: 0.1\nseed: 5\nobstacles:\n"
         "  - id: walker\n    disc: {x_m: 33.0, y_m: 46.5, radius_m: 0.3}\n"
         "    path: {points: [{t_s: 3.0, x_m: 33.0, y_m: 46.5}, {t_s: 7.0, x_m: 33.0, y_m: "
         "42.9}]}\n"
         "  - id: kiosk\n    disc: {x_m: 31.5, y_m: 44.6, radius_m: 0.4}\n";
}

class DriveE2eTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DriveE2eTest, ArrivesWithoutCollisionAndWritesAnAnimation) {
  server::ArtifactChoice artifacts = server::DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR);
  artifacts.model = GetParam();
  artifacts.map = "Berlin_1_512";
  server::ServerOptions options;
  options.max_inflight = 1;
  options.log_requests = false;
  auto s = server::LoopbackServer::Start(artifacts, options);
  ASSERT_TRUE(s.ok()) << s.status();
  server::TempDir dir;
  const auto scenario = dir.path() / "street.yaml";
  std::ofstream(scenario) << ScenarioText(GetParam());
  const auto svg = dir.path() / "drive.svg";
  const auto out = dir.path() / "out";
  const std::string cmd = absl::StrFormat(
      "%s/bin/lcplan drive %s --server %s --json --svg %s --map-dir %s/data/maps >%s 2>&1",
      LCPLAN_BINARY_DIR, scenario.string(), (*s)->address(), svg.string(), LCPLAN_SOURCE_DIR,
      out.string());
  ASSERT_EQ(RunShell(cmd), 0) << ReadAll(out);
  const nlohmann::json j = nlohmann::json::parse(ReadAll(out));
  EXPECT_TRUE(j["arrived"].get<bool>()) << j.dump();
  EXPECT_EQ(j["collisions"].get<int>(), 0) << j.dump();
  EXPECT_GT(j["smallest_separation_m"].get<double>(), 0.0);
  EXPECT_GE(j["replans"].get<int>(), 2);
  EXPECT_EQ(j["replans_within_deadline"].get<int>(), j["replans"].get<int>()) << j.dump();
  EXPECT_LT(j["time_to_goal_s"].get<double>(), 60.0);

  // The animation: well-formed XML (xmllint), the robot and the walker animated, with values
  // that change over time, and a clock.
  ASSERT_TRUE(std::filesystem::exists(svg));
  EXPECT_EQ(RunShell("xmllint --noout " + svg.string()), 0);
  const std::string text = ReadAll(svg);
  const std::regex robot(
      R"re(<g id="robot"><animateTransform attributeName="transform" type="translate"[^>]*values="([^"]*)")re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, robot));
  std::set<std::string> positions;
  std::stringstream values(m[1].str());
  for (std::string v; std::getline(values, v, ';');) positions.insert(v);
  EXPECT_GT(positions.size(), 10u);  // the robot moves
  EXPECT_NE(text.find("id=\"obstacle-walker\"><animateTransform"), std::string::npos);
  EXPECT_NE(text.find("t = 1.0 s"), std::string::npos);
  EXPECT_EQ(text.find("<script"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(BothRobots, DriveE2eTest,
                         ::testing::Values("first_order", "second_order"));

}  // namespace
}  // namespace lcplan::client
