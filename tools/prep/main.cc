// lcplan-prep: offline map preparation.
//   lcplan-prep bundle MAP -o OUT.lcmap [--resolution-m R] [--origin-x-m X --origin-y-m Y]
//                      [--radius-m 0.3] [--json]
//     MAP: a MovingAI .map, a ROS map_server .yaml/.yml (PGM or PNG image), or a .png/.pgm
//     occupancy image (needs --resolution-m).
//   lcplan-prep render BUNDLE -o OUT.png|OUT.svg [--goal x,y] [--region x0,y0,x1,y1] [--json]
#include <openssl/evp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/jsonl/json_line.h"
#include "lcplan/map/grid_map.h"
#include "lcplan/mapfile/map_file.h"
#include "render.h"

namespace lcplan::prep {
namespace {

using jsonl::Json;
using jsonl::PrintJsonLine;

std::string Sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &len, EVP_sha256(), nullptr);
  std::string hex;
  for (unsigned int i = 0; i < len; ++i) hex += absl::StrFormat("%02x", digest[i]);
  return hex;
}

int Fail(const absl::Status& s) {
  std::fprintf(stderr, "lcplan-prep: %s\n", std::string(s.message()).c_str());
  return 1;
}

// One status line on stderr when it is a terminal.
void Progress(const std::string& what) {
  if (isatty(2) == 1) std::fprintf(stderr, "\r%s\033[K", what.c_str());
}
void ProgressDone() {
  if (isatty(2) == 1) std::fprintf(stderr, "\r\033[K");
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct BundleArgs {
  std::string map_path;
  std::string output;
  double resolution_m = 0.0;  // 0: the format's (a .map: kDefaultResolutionM; a ROS YAML's own)
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double radius_m = 0.3;
  bool json = false;
};

const char* FormatName(mapfile::MapFormat f) {
  switch (f) {
    case mapfile::MapFormat::kMovingAi:
      return "movingai";
    case mapfile::MapFormat::kRosYaml:
      return "ros_map_server";
    case mapfile::MapFormat::kPng:
      return "png";
    case mapfile::MapFormat::kPgm:
      return "pgm";
  }
  return "unknown";
}

int RunBundle(const BundleArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  Progress("reading " + a.map_path);
  mapfile::LoadOptions load;
  load.resolution_m = a.resolution_m;
  load.origin = map::MapOrigin{a.origin_x_m, a.origin_y_m};
  absl::StatusOr<mapfile::LoadedMap> loaded = mapfile::LoadMapFile(a.map_path, load);
  if (!loaded.ok()) return Fail(loaded.status());
  const mapfile::MapFormat format = loaded->format;
  map::GridMap grid = std::move(loaded->map);
  bundle::BundleOptions options;
  options.radius_m = a.radius_m;
  options.source_file = std::filesystem::path(a.map_path).filename().string();
  options.source_sha256 = Sha256Hex(loaded->bytes);
  Progress("building bundle of " + grid.name());
  absl::StatusOr<std::shared_ptr<const bundle::Bundle>> bundle =
      bundle::Bundle::Build(std::move(grid), options);
  if (!bundle.ok()) return Fail(bundle.status());
  Progress("writing " + a.output);
  if (absl::Status s = (*bundle)->Save(a.output); !s.ok()) return Fail(s);
  ProgressDone();
  const bundle::Bundle& b = **bundle;
  const double elapsed = Seconds(t0);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(a.output, ec);
  if (a.json) {
    int64_t robot_free_cells = 0;
    for (int64_t n : b.free_space().component_sizes()) robot_free_cells += n;
    Json j;
    j["map"] = b.name();
    j["output"] = a.output;
    j["width_cells"] = b.map().width();
    j["height_cells"] = b.map().height();
    j["resolution_m"] = b.resolution_m();
    j["radius_m"] = b.radius_m();
    j["free_cells"] = b.map().free_cells();
    j["robot_free_cells"] = robot_free_cells;
    j["free_components"] = b.free_space().component_count();
    j["medial_axis_nodes"] = b.medial_axis().node_count();
    j["medial_axis_edges"] = b.medial_axis().edge_count();
    j["build_s"] = b.build_elapsed_s();
    j["bytes"] = ec ? 0 : static_cast<uint64_t>(bytes);
    j["elapsed_s"] = elapsed;
    j["format"] = FormatName(format);
    j["origin_x_m"] = b.map().origin().x_m;
    j["origin_y_m"] = b.map().origin().y_m;
    PrintJsonLine(j);
  } else {
    const map::GridFrame& f = b.map().frame();
    std::printf(
        "%s: %dx%d cells of %g m at x %g..%g m, y %g..%g m, %zu free, medial axis %zu nodes / %zu "
        "edges -> %s (%.2f s)\n",
        b.name().c_str(), f.width(), f.height(), f.resolution_m(), f.min_x_m(), f.max_x_m(),
        f.min_y_m(), f.max_y_m(), b.map().free_cells(), b.medial_axis().node_count(),
        b.medial_axis().edge_count(), a.output.c_str(), elapsed);
  }
  return 0;
}

struct RenderArgs {
  std::string bundle_path;
  std::string output;
  std::vector<double> goal;
  std::vector<double> region;
  int panel_px = 720;
  int arrow_spacing_px = 18;
  double w = -1.0;
  bool json = false;
};

int RunRender(const RenderArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  bundle::BundleRuntimeOptions runtime;
  if (a.w >= 0.0) runtime.fields.w = a.w;
  absl::StatusOr<std::shared_ptr<const bundle::Bundle>> bundle =
      bundle::LoadBundle(a.bundle_path, runtime);
  if (!bundle.ok()) return Fail(bundle.status());
  RenderOptions o;
  o.panel_px = a.panel_px;
  o.arrow_spacing_px = a.arrow_spacing_px;
  if (!a.goal.empty()) o.goal = std::array<double, 2>{a.goal[0], a.goal[1]};
  if (!a.region.empty()) {
    o.region = std::array<double, 4>{a.region[0], a.region[1], a.region[2], a.region[3]};
  }
  absl::StatusOr<image::Canvas> canvas = RenderBundle(**bundle, o);
  if (!canvas.ok()) return Fail(canvas.status());
  if (absl::Status s = canvas->Write(a.output); !s.ok()) return Fail(s);
  if (a.json) {
    Json j;
    j["bundle"] = a.bundle_path;
    j["output"] = a.output;
    j["width_px"] = canvas->width();
    j["height_px"] = canvas->height();
    j["elapsed_s"] = Seconds(t0);
    PrintJsonLine(j);
  } else {
    std::printf("%s: %dx%d px\n", a.output.c_str(), canvas->width(), canvas->height());
  }
  return 0;
}

}  // namespace
}  // namespace lcplan::prep

int main(int argc, char** argv) {
  using lcplan::prep::BundleArgs;
  using lcplan::prep::RenderArgs;
  CLI::App app{
      "lcplan-prep: map bundles (distance field, medial axis, vector fields) and pictures"};
  app.require_subcommand(1);

  BundleArgs b;
  CLI::App* bundle = app.add_subcommand(
      "bundle",
      "Build the map bundle (.lcmap) of a map file: grid, clearance, medial axis graph, repulsive "
      "field. The format comes from the extension: .map (MovingAI, origin 0,0), .yaml/.yml (a ROS "
      "map_server map: its YAML names a PGM or PNG image and gives resolution, origin, negate and "
      "thresholds; unknown cells count as blocked), .png/.pgm (a plain occupancy image: dark is "
      "occupied, with map_server's default thresholds; needs --resolution-m). World coordinates "
      "of the bundle are the map's frame (its origin is the image's lower-left corner).");
  bundle->add_option("map", b.map_path, "map file: .map, .yaml/.yml, .png or .pgm")
      ->required()
      ->check(CLI::ExistingFile);
  bundle->add_option("-o,--output", b.output, "output bundle (.lcmap)")->required();
  bundle
      ->add_option("--resolution-m", b.resolution_m,
                   "cell size, metres: a .map's (default 0.1) or an image's (required); not "
                   "with a ROS YAML, which gives its own")
      ->check(CLI::PositiveNumber);
  bundle->add_option("--origin-x-m", b.origin_x_m,
                     "plain image: world x of its lower-left corner, metres (default 0)");
  bundle->add_option("--origin-y-m", b.origin_y_m,
                     "plain image: world y of its lower-left corner, metres (default 0)");
  bundle->add_option("--radius-m", b.radius_m, "robot disc radius, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  bundle->add_flag("--json", b.json, "print one JSON line of results");

  RenderArgs r;
  CLI::App* render = app.add_subcommand(
      "render", std::string("Draw a bundle as PNG or SVG: the map, the medial axis and U_rep; with "
                            "--goal also U_att and U_int (one panel each).\n") +
                    lcplan::prep::kRenderLegend);
  render->add_option("bundle", r.bundle_path, "map bundle (.lcmap)")
      ->required()
      ->check(CLI::ExistingFile);
  render->add_option("-o,--output", r.output, "output picture: PNG, or SVG when it ends in .svg")
      ->required();
  render->add_option("--goal", r.goal, "goal x,y in metres (world frame: x right, y up)")
      ->delimiter(',')
      ->expected(2);
  render->add_option("--region", r.region, "world rectangle x0,y0,x1,y1 in metres (a close-up)")
      ->delimiter(',')
      ->expected(4);
  render->add_option("--panel-px", r.panel_px, "longest side of each panel, pixels")
      ->capture_default_str();
  render->add_option("--arrow-spacing-px", r.arrow_spacing_px, "arrow lattice spacing, pixels")
      ->capture_default_str();
  render->add_option("--w", r.w, "weight of U_rep in U_int (default: the library's)")
      ->check(CLI::Range(0.0, 1.0));
  render->add_flag("--json", r.json, "print one JSON line of results");

  CLI11_PARSE(app, argc, argv);
  if (app.got_subcommand(bundle)) return lcplan::prep::RunBundle(b);
  if (app.got_subcommand(render)) return lcplan::prep::RunRender(r);
  return 2;
}
