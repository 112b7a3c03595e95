#include "server/catalog.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <system_error>
#include <vector>

#include "absl/strings/str_format.h"
#include "server/convert.h"
#include "server/names.h"

namespace lcplan::server {
namespace {

namespace fs = std::filesystem;

// The files of `dir` ending in `suffix` that may be read (see catalog.h), sorted; possibly none.
// Each file refused for its name, its kind or its link goes to `refused`, naming it.
absl::StatusOr<std::vector<fs::path>> ListFiles(const std::string& dir, const std::string& suffix,
                                                const char* flag, const CatalogOptions& options,
                                                std::vector<absl::Status>* refused) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) {
    return absl::NotFoundError(
        absl::StrFormat("%s %s: cannot read the directory: %s", flag, dir, ec.message()));
  }
  const fs::path root = fs::weakly_canonical(fs::absolute(dir), ec);
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : it) {
    if (e.path().extension() != suffix) continue;
    const std::string shown = LogEscape(e.path().string());
    if (!e.is_regular_file(ec)) continue;  // FIFOs, devices, directories: never opened
    if (!IsValidName(e.path().stem().string())) {
      refused->push_back(absl::InvalidArgumentError(absl::StrFormat(
          "%s: the file name is not a valid name (%s only); skipped", shown, kNameCharacters)));
      continue;
    }
    if (e.is_symlink(ec) && !options.allow_links_outside) {
      const fs::path target = fs::weakly_canonical(e.path(), ec);
      const auto [r, t] = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
      if (ec || r != root.end()) {
        refused->push_back(absl::PermissionDeniedError(absl::StrFormat(
            "%s: a link to %s, outside %s %s; skipped (copy the file in, or start the server "
            "with --allow-artifact-links-outside)",
            shown, LogEscape(target.string()), flag, LogEscape(dir))));
        continue;
      }
    }
    files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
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

// The size cap, checked on the stamp before the loader reads a byte.
absl::Status CheckSize(const fs::path& path, const FileStamp& stamp,
                       const CatalogOptions& options) {
  if (stamp.size_bytes <= options.max_artifact_bytes) return absl::OkStatus();
  return absl::FailedPreconditionError(
      absl::StrFormat("%s: %d bytes, larger than --max-artifact-mb (%d bytes); skipped unread",
                      LogEscape(path.string()), stamp.size_bytes, options.max_artifact_bytes));
}

absl::StatusOr<ModelEntry> LoadModel(const fs::path& path, const FileStamp& stamp,
                                     const CatalogOptions& options) {
  if (absl::Status s = CheckSize(path, stamp, options); !s.ok()) return s;
  absl::StatusOr<std::shared_ptr<const learn::Controller>> c = learn::Controller::Load(path);
  if (!c.ok()) return c.status();
  return ModelEntry{*c, DescribeModel(path.stem().string(), **c), stamp};
}

absl::StatusOr<MapEntry> LoadMap(const fs::path& path, const FileStamp& stamp,
                                 const CatalogOptions& options) {
  if (absl::Status s = CheckSize(path, stamp, options); !s.ok()) return s;
  absl::StatusOr<std::shared_ptr<const bundle::Bundle>> b = bundle::LoadBundle(path);
  if (!b.ok()) return b.status();
  return MapEntry{*b, DescribeMap(path.stem().string(), **b), stamp};
}

// One directory's part of a rescan: `next` gets every listed file's entry (reused from `previous`
// when its stamp is unchanged, else loaded; a failed load keeps the previous entry, if any). A
// file that failed in `previous` with the same stamp is not read again: it stays failed.
template <typename Entry, typename LoadFn>
void RescanPart(const std::vector<fs::path>& files, const std::map<std::string, Entry>& previous,
                const std::map<std::string, Catalog::Failed>& previous_failed, LoadFn load,
                const CatalogOptions& options, std::map<std::string, Entry>* next,
                std::map<std::string, Catalog::Failed>* next_failed,
                std::vector<absl::Status>* failures, RescanResult* result) {
  for (const fs::path& path : files) {
    const std::string name = path.stem().string();
    const FileStamp stamp = StampOf(path);
    auto old = previous.find(name);
    if (old != previous.end() && old->second.stamp == stamp) {
      (*next)[name] = old->second;
      ++result->unchanged;
      continue;
    }
    auto failed = previous_failed.find(path.string());
    absl::StatusOr<Entry> entry = failed != previous_failed.end() && failed->second.stamp == stamp
                                      ? absl::StatusOr<Entry>(failed->second.status)
                                      : load(path, stamp, options);
    if (entry.ok()) {
      (*next)[name] = *std::move(entry);
      ++result->loaded;
      continue;
    }
    if (failed != previous_failed.end() && failed->second.stamp == stamp) {
      ++result->still_failing;
    } else {
      failures->push_back(entry.status());
    }
    (*next_failed)[path.string()] = {stamp, entry.status()};
    if (old != previous.end()) (*next)[name] = old->second;
  }
  for (const auto& [name, entry] : previous) result->removed += next->count(name) == 0 ? 1 : 0;
}

}  // namespace

std::shared_ptr<const Catalog> Catalog::Empty() {
  return std::shared_ptr<const Catalog>(new Catalog);
}

absl::StatusOr<std::unique_ptr<const Catalog>> Catalog::Load(const std::string& models_dir,
                                                             const std::string& maps_dir,
                                                             const CatalogOptions& options) {
  RescanResult result = Rescan(*Empty(), models_dir, maps_dir, options);
  for (const auto* failures :
       {&result.directory_failures, &result.model_failures, &result.map_failures}) {
    if (!failures->empty()) return failures->front();
  }
  if (result.catalog->models().empty()) {
    return absl::FailedPreconditionError(
        absl::StrFormat("--models %s: no *.lcm files", LogEscape(models_dir)));
  }
  if (result.catalog->maps().empty()) {
    return absl::FailedPreconditionError(
        absl::StrFormat("--maps %s: no *.lcmap files", LogEscape(maps_dir)));
  }
  return std::unique_ptr<const Catalog>(new Catalog(*result.catalog));
}

RescanResult Catalog::Rescan(const Catalog& previous, const std::string& models_dir,
                             const std::string& maps_dir, const CatalogOptions& options) {
  RescanResult result;
  std::vector<absl::Status> model_refused, map_refused;
  absl::StatusOr<std::vector<fs::path>> models =
      ListFiles(models_dir, ".lcm", "--models", options, &model_refused);
  absl::StatusOr<std::vector<fs::path>> maps =
      ListFiles(maps_dir, ".lcmap", "--maps", options, &map_refused);
  if (!models.ok()) result.directory_failures.push_back(models.status());
  if (!maps.ok()) result.directory_failures.push_back(maps.status());
  if (!result.directory_failures.empty()) return result;
  std::shared_ptr<Catalog> next(new Catalog);
  RescanPart(*models, previous.models_, previous.failed_, LoadModel, options, &next->models_,
             &next->failed_, &result.model_failures, &result);
  RescanPart(*maps, previous.maps_, previous.failed_, LoadMap, options, &next->maps_,
             &next->failed_, &result.map_failures, &result);
  result.model_failures.insert(result.model_failures.end(), model_refused.begin(),
                               model_refused.end());
  result.map_failures.insert(result.map_failures.end(), map_refused.begin(), map_refused.end());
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
