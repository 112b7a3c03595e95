// The offline tools' --json lines, through the real binaries: file and map names with quotes,
// backslashes and control characters come back unchanged when the line is parsed, and the
// documented fields are there.
#include "tests/tools/run_tool.h"

namespace lcplan::tools_test {
namespace {

TEST_F(ToolsJsonTest, PrepBundleAndRenderRoundTripAwkwardNames) {
  const fs::path bundle = dir_.path() / (kAwkward + ".lcmap");
  RunResult r = RunTool(
      dir_.path(), "lcplan-prep",
      {"bundle", map_path_.string(), "-o", bundle.string(), "--resolution-m", "0.5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::vector<Json> lines = JsonLines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0].at("map"), kAwkward);
  EXPECT_EQ(lines[0].at("output"), bundle.string());
  EXPECT_EQ(Keys(lines[0]), (std::vector<std::string>{
                                "map", "output", "width_cells", "height_cells", "resolution_m",
                                "radius_m", "free_cells", "robot_free_cells", "free_components",
                                "medial_axis_nodes", "medial_axis_edges", "build_s", "bytes",
                                "elapsed_s", "format", "origin_x_m", "origin_y_m"}));
  EXPECT_EQ(lines[0].at("format"), "movingai");
  EXPECT_EQ(lines[0].at("origin_x_m"), 0.0);
  EXPECT_EQ(lines[0].at("width_cells"), 48);
  EXPECT_EQ(lines[0].at("resolution_m"), 0.5);

  const fs::path png = dir_.path() / (kAwkward + ".png");
  r = RunTool(dir_.path(), "lcplan-prep",
              {"render", bundle.string(), "-o", png.string(), "--panel-px", "96", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  lines = JsonLines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0].at("bundle"), bundle.string());
  EXPECT_EQ(lines[0].at("output"), png.string());
  EXPECT_EQ(Keys(lines[0]),
            (std::vector<std::string>{"bundle", "output", "width_px", "height_px", "elapsed_s"}));
  EXPECT_TRUE(fs::exists(png));
}

TEST_F(ToolsJsonTest, TrainCommandsRoundTripAwkwardNames) {
  const fs::path data = dir_.path() / (kAwkward + ".lcd");
  RunResult r = RunTool(dir_.path(), "lcplan-train",
                        {"datagen", "--system", "first_order", "--controls", "3000", "--threads",
                         "1", "--seed", "3", "-o", data.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::vector<Json> lines = JsonLines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0].at("output"), data.string());
  EXPECT_EQ(lines[0].at("system"), "first_order");
  EXPECT_EQ(lines[0].at("seed"), 3);
  EXPECT_EQ(Keys(lines[0]),
            (std::vector<std::string>{"system", "output", "seed", "threads", "controls_compared",
                                      "discretized_controls", "random_controls", "kept",
                                      "kept_fraction", "elapsed_s", "epsilon", "dispersion",
                                      "origins", "velocity_histogram"}));
  EXPECT_EQ(Keys(lines[0].at("velocity_histogram")),
            (std::vector<std::string>{"bins", "v_min_mps", "v_max_mps", "counts"}));
  EXPECT_TRUE(lines[0].at("velocity_histogram").at("counts").is_array());

  const fs::path model = dir_.path() / (kAwkward + ".lcm");
  const fs::path csv = dir_.path() / (kAwkward + ".csv");
  r = RunTool(dir_.path(), "lcplan-train",
              {"train", "--data", data.string(), "-o", model.string(), "--epochs", "2", "--hidden",
               "8", "--curve-csv", csv.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  lines = JsonLines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0].at("output"), model.string());
  EXPECT_EQ(lines[0].at("curve_csv"), csv.string());
  EXPECT_EQ(lines[0].at("curve_png"), model.string() + ".curve.png");
  EXPECT_EQ(lines[0].at("epochs"), 2);

  // The directory as people type it, with a trailing slash: the pictures' paths have no "//".
  const fs::path pictures = dir_.path() / (kAwkward + " pictures");
  fs::create_directory(pictures);
  r = RunTool(dir_.path(), "lcplan-train",
              {"eval", "--model", model.string(), "--data", data.string(), "--targets", "20",
               "--png-dir", pictures.string() + "/", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  lines = JsonLines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0].at("model"), model.string());
  EXPECT_TRUE(lines[0].contains("validation_examples"));
  ASSERT_FALSE(lines[0].at("pictures").empty());
  for (const Json& p : lines[0].at("pictures")) {
    const std::string path = p.get<std::string>();
    EXPECT_EQ(path.rfind(pictures.string() + "/", 0), 0u) << path;
    EXPECT_EQ(path.find("//"), std::string::npos) << path;
    EXPECT_TRUE(fs::exists(path)) << path;
  }
}

}  // namespace
}  // namespace lcplan::tools_test
