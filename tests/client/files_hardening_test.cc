// Hardening (issue 33) of what the client and the map readers do with files they are given:
// robot names from runs.jsonl in output paths (item 6), a ROS YAML's `image:` (item 7) and where
// the report's plot script is found (item 10).
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "absl/strings/str_format.h"
#include "client/experiment/report.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lcplan/mapfile/map_file.h"
#include "tests/support/temp_dir.h"

namespace lcplan {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using lcplan::testing::TempDir;

void Write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

TEST(ReportPathsTest, RobotNamesThatAreNotPlainFileNamesAreRefused) {
  TempDir dir;
  const fs::path in = dir.path() / "runs";
  const fs::path escape = dir.path() / "escaped";
  fs::create_directories(in);
  // A robot name with "..": curves_<robot>.json and paths_<robot>.json land in `escape` once
  // curves_a/ and paths_a/ exist (the plot script's os.path.join takes an absolute name as is).
  const std::string robot = "a/../../escaped/x";
  Write(in / "runs.jsonl",
        "{\"key\":\"a\",\"robot\":\"" + robot +
            "\",\"map\":\"m\",\"planner\":\"dirt_ma\",\"blossom\":8,\"problem\":0,\"seed\":1,"
            "\"solved\":false,\"cost_s\":null,\"first_solution_s\":null,"
            "\"first_solution_iteration\":null,\"first_solution_cost_s\":null,\"iterations\":1,"
            "\"elapsed_s\":1,\"lower_bound_s\":1,\"bottleneck_clearance_m\":1}\n");
  fs::create_directories(escape);
  fs::create_directories(in / "curves_a");
  fs::create_directories(in / "paths_a");
  client::experiment::ReportFlags flags;
  flags.in_dir = in.string();
  flags.figures = false;
  EXPECT_EQ(client::experiment::RunReport(flags), 1);
  EXPECT_TRUE(fs::is_empty(escape)) << "nothing written outside the report's directory";
  EXPECT_FALSE(fs::exists(in / "results.md"));
  for (const char* bad : {"", ".", "..", "../up", "a/b", "sp ace", "nl\n"}) {
    EXPECT_FALSE(client::experiment::IsPlainFileNameComponent(bad)) << bad;
  }
  EXPECT_TRUE(client::experiment::IsPlainFileNameComponent("second_order"));
}

TEST(PlotScriptTest, FoundNextToTheProgram) {
  TempDir dir;
  const fs::path bin = dir.path() / "bin";
  fs::create_directories(bin);
  const fs::path exe = bin / "lcplan";
  EXPECT_EQ(client::experiment::FindPlotScript("/x/flag.py", exe), "/x/flag.py");
  // Nothing installed: the source tree's (a build's fallback).
  EXPECT_THAT(client::experiment::FindPlotScript("", exe),
              HasSubstr("bench/experiments/plot_experiment.py"));
  fs::create_directories(dir.path() / "share" / "lcplan");
  Write(dir.path() / "share" / "lcplan" / "plot_experiment.py", "#");
  EXPECT_EQ(client::experiment::FindPlotScript("", exe),
            (dir.path() / "share" / "lcplan" / "plot_experiment.py").string());
  Write(bin / "plot_experiment.py", "#");
  EXPECT_EQ(client::experiment::FindPlotScript("", exe), (bin / "plot_experiment.py").string());
}

TEST(PlotScriptTest, TheBuildInstallsItNextToTheClient) {
  EXPECT_TRUE(fs::is_regular_file(fs::path(LCPLAN_BINARY_DIR) / "bin" / "plot_experiment.py"));
}

TEST(RosImageTest, OnlyRegularFilesOfBoundedSize) {
  TempDir dir;
  const fs::path yaml = dir.path() / "floor.yaml";
  const std::string rest =
      "resolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n";
  Write(yaml, "image: /dev/zero\n" + rest);
  absl::StatusOr<mapfile::LoadedMap> map = mapfile::LoadMapFile(yaml.string(), {});
  ASSERT_FALSE(map.ok());
  EXPECT_THAT(std::string(map.status().message()),
              HasSubstr("image: /dev/zero: not a regular file"));
  // A regular image over the cap: refused from its size.
  {
    std::ofstream big(dir.path() / "big.pgm", std::ios::binary);
    big.seekp(1 << 20);
    big.put('\0');
  }
  Write(yaml, "image: big.pgm\n" + rest);
  mapfile::LoadOptions options;
  options.max_file_bytes = 1000;
  map = mapfile::LoadMapFile(yaml.string(), options);
  ASSERT_FALSE(map.ok());
  EXPECT_THAT(std::string(map.status().message()), HasSubstr("more than the 1000 bytes"));
}

}  // namespace
}  // namespace lcplan
