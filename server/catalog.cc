#include "server/catalog.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <system_error>
#include <vector>

#include "absl/strings/str_format.h"
#include "server/convert.h"

namespace lcplan::server {
namespace {

namespace fs = std::filesystem;

// Regular files in `dir` ending in `suffix`, sorted; possibly none.
absl::StatusOr<std::vector<fs::path>> ListFiles(const std::string& dir, const std::string& suffix,
                                                const char* flag) {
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
  return files;
}

// ListFiles, and at least one file.
absl::StatusOr<std::vector<fs::path>> ListArtifacts(const std::string& dir,
                                                    const std::string& suffix, const char* flag) {
  absl::StatusOr<std::vector<fs::path>> files = ListFiles(dir, suffix, flag);
  if (files.ok() && files->empty()) {
    return absl::FailedPreconditionError(absl::StrFormat("%s %s: no *%s files", flag, dir, suffix));
  }
  return files;
}

// Size and modification time; zero when they cannot be read (the load then reports the error).
FileStamp StampOf(const fs::path& path) {
  std::error_code ec;
  FileStamp stamp;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec) stamp.size_bytes = size;
  const fs::file_time_type mtime = fs::last_write_time(path, ec);
  if (!ec) {
    stamp.mtime_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(mtime.time_since_epoch()).count();
  }
  return stamp;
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
  info.set_footprint_radius_m(c.footprint_radius_m());
  info.set_robot_name(c.model().robot().name());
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
  info.set_origin_x_m(m.origin().x_m);
  info.set_origin_y_m(m.origin().y_m);
  info.set_radius_m(b.radius_m());
  info.set_free_cells(m.free_cells());
  info.set_medial_axis_nodes(b.medial_axis().node_count());
  info.set_medial_axis_edges(b.medial_axis().edge_count());
  return info;
}

absl::StatusOr<ModelEntry> LoadModel(const fs::path& path) {
  const FileStamp stamp = StampOf(path);
  absl::StatusOr<std::shared_ptr<const learn::Controller>> c = learn::Controller::Load(path);
  if (!c.ok()) return c.status();
  return ModelEntry{*c, DescribeModel(path.stem().string(), **c), stamp};
}

absl::StatusOr<MapEntry> LoadMap(const fs::path& path) {
  const FileStamp stamp = StampOf(path);
  absl::StatusOr<std::shared_ptr<const bundle::Bundle>> b = bundle::LoadBundle(path);
  if (!b.ok()) return b.status();
  return MapEntry{*b, DescribeMap(path.stem().string(), **b), stamp};
}

// One directory's part of a rescan: `next` gets every listed file's entry (reused from `previous`
// when its stamp is unchanged, else loaded; a failed load keeps the previous entry, if any).
template <typename Entry, typename LoadFn>
void RescanPart(const std::vector<fs::path>& files, const std::map<std::string, Entry>& previous,
                LoadFn load, std::map<std::string, Entry>* next,
                std::vector<absl::Status>* failures, RescanResult* result) {
  for (const fs::path& path : files) {
    const std::string name = path.stem().string();
    auto old = previous.find(name);
    if (old != previous.end() && old->second.stamp == StampOf(path)) {
      (*next)[name] = old->second;
      ++result->unchanged;
      continue;
    }
    absl::StatusOr<Entry> entry = load(path);
    if (entry.ok()) {
      (*next)[name] = *std::move(entry);
      ++result->loaded;
      continue;
    }
    failures->push_back(entry.status());
    if (old != previous.end()) (*next)[name] = old->second;
  }
  for (const auto& [name, entry] : previous) result->removed += next->count(name) == 0 ? 1 : 0;
}

}  // namespace

absl::StatusOr<std::unique_ptr<const Catalog>> Catalog::Load(const std::string& models_dir,
                                                             const std::string& maps_dir) {
  std::unique_ptr<Catalog> catalog(new Catalog);
  absl::StatusOr<std::vector<fs::path>> models = ListArtifacts(models_dir, ".lcm", "--models");
  if (!models.ok()) return models.status();
  for (const fs::path& path : *models) {
    absl::StatusOr<ModelEntry> entry = LoadModel(path);
    if (!entry.ok()) return entry.status();
    catalog->models_[path.stem().string()] = *std::move(entry);
  }
  absl::StatusOr<std::vector<fs::path>> maps = ListArtifacts(maps_dir, ".lcmap", "--maps");
  if (!maps.ok()) return maps.status();
  for (const fs::path& path : *maps) {
    absl::StatusOr<MapEntry> entry = LoadMap(path);
    if (!entry.ok()) return entry.status();
    catalog->maps_[path.stem().string()] = *std::move(entry);
  }
  return std::unique_ptr<const Catalog>(std::move(catalog));
}

RescanResult Catalog::Rescan(const Catalog& previous, const std::string& models_dir,
                             const std::string& maps_dir) {
  RescanResult result;
  absl::StatusOr<std::vector<fs::path>> models = ListFiles(models_dir, ".lcm", "--models");
  absl::StatusOr<std::vector<fs::path>> maps = ListFiles(maps_dir, ".lcmap", "--maps");
  if (!models.ok()) result.directory_failures.push_back(models.status());
  if (!maps.ok()) result.directory_failures.push_back(maps.status());
  if (!result.directory_failures.empty()) return result;
  std::shared_ptr<Catalog> next(new Catalog);
  RescanPart(*models, previous.models_, LoadModel, &next->models_, &result.model_failures, &result);
  RescanPart(*maps, previous.maps_, LoadMap, &next->maps_, &result.map_failures, &result);
  result.catalog = std::move(next);
  return result;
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
