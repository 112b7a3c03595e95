#include "server/catalog.h"

#include <algorithm>
#include <filesystem>
#include <system_error>
#include <vector>

#include "absl/strings/str_format.h"
#include "server/convert.h"

namespace lcplan::server {
namespace {

namespace fs = std::filesystem;

// Regular files in `dir` ending in `suffix`, sorted.
absl::StatusOr<std::vector<fs::path>> ListArtifacts(const std::string& dir,
                                                    const std::string& suffix, const char* flag) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) {
    return absl::NotFoundError(
        absl::StrFormat("%s %s: cannot read the directory: %s", flag, dir, ec.message()));
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : it) {
    if (e.is_regular_file() && e.path().extension() == suffix) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    return absl::FailedPreconditionError(absl::StrFormat("%s %s: no *%s files", flag, dir, suffix));
  }
  return files;
}

v1::ModelInfo DescribeModel(const std::string& name, const learn::Controller& c) {
  const dynamics::Robot& robot = c.robot();
  v1::ModelInfo info;
  info.set_name(name);
  info.set_system(std::string(dynamics::SystemName(robot.system())));
  for (const std::string& s : StateNames(robot)) info.add_state_names(s);
  for (const std::string& s : ControlNames(robot)) info.add_control_names(s);
  for (int i = 0; i < dynamics::Robot::kControlDim; ++i) {
    info.add_control_min(-robot.control_max());
    info.add_control_max(robot.control_max());
  }
  info.set_track_width_m(robot.track_width_m());
  info.set_wheel_speed_max_mps(robot.wheel_speed_max_mps());
  info.set_step_s(robot.step_s());
  info.set_t_min_s(c.t_min_s());
  info.set_t_max_s(c.t_max_s());
  info.set_parameters(c.parameter_count());
  info.set_validation_loss(c.training().validation_loss());
  return info;
}

v1::MapInfo DescribeMap(const std::string& name, const bundle::Bundle& b) {
  const map::GridMap& m = b.map();
  v1::MapInfo info;
  info.set_name(name);
  info.set_width_cells(m.width());
  info.set_height_cells(m.height());
  info.set_resolution_m(m.resolution_m());
  info.set_width_m(m.width_m());
  info.set_height_m(m.height_m());
  info.set_radius_m(b.radius_m());
  info.set_free_cells(m.free_cells());
  info.set_medial_axis_nodes(b.medial_axis().node_count());
  info.set_medial_axis_edges(b.medial_axis().edge_count());
  return info;
}

}  // namespace

absl::StatusOr<std::unique_ptr<const Catalog>> Catalog::Load(const std::string& models_dir,
                                                             const std::string& maps_dir) {
  std::unique_ptr<Catalog> catalog(new Catalog);
  absl::StatusOr<std::vector<fs::path>> models = ListArtifacts(models_dir, ".lcm", "--models");
  if (!models.ok()) return models.status();
  for (const fs::path& path : *models) {
    absl::StatusOr<std::shared_ptr<const learn::Controller>> c = learn::Controller::Load(path);
    if (!c.ok()) return c.status();
    const std::string name = path.stem().string();
    catalog->models_[name] = {*c, DescribeModel(name, **c)};
  }
  absl::StatusOr<std::vector<fs::path>> maps = ListArtifacts(maps_dir, ".lcmap", "--maps");
  if (!maps.ok()) return maps.status();
  for (const fs::path& path : *maps) {
    absl::StatusOr<std::shared_ptr<const bundle::Bundle>> b = bundle::LoadBundle(path);
    if (!b.ok()) return b.status();
    const std::string name = path.stem().string();
    catalog->maps_[name] = {*b, DescribeMap(name, **b)};
  }
  return std::unique_ptr<const Catalog>(std::move(catalog));
}

const MapEntry* Catalog::FindMap(const std::string& name) const {
  auto it = maps_.find(name);
  return it == maps_.end() ? nullptr : &it->second;
}

const ModelEntry* Catalog::FindModel(const std::string& name) const {
  auto it = models_.find(name);
  return it == models_.end() ? nullptr : &it->second;
}

}  // namespace lcplan::server
