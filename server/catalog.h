// What the server has loaded: every controller model (*.lcm) and map bundle (*.lcmap) of two
// directories, named by file stem, with the facts ListModels / ListMaps report.
//
// Thread-safety: immutable after Load(); share freely.
#ifndef LCPLAN_SERVER_CATALOG_H_
#define LCPLAN_SERVER_CATALOG_H_

#include <map>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/learn/controller.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::server {

struct MapEntry {
  std::shared_ptr<const bundle::Bundle> bundle;
  v1::MapInfo info;
};

struct ModelEntry {
  std::shared_ptr<const learn::Controller> controller;
  v1::ModelInfo info;
};

class Catalog {
 public:
  // Loads every regular file ending in .lcm from `models_dir` and .lcmap from `maps_dir`
  // (non-recursive, sorted by name). Errors: the first artifact that fails to load (its message
  // names the file), a directory that cannot be read, or a directory with no artifact
  // (kFailedPrecondition naming the directory).
  static absl::StatusOr<std::unique_ptr<const Catalog>> Load(const std::string& models_dir,
                                                             const std::string& maps_dir);

  // nullptr when unknown.
  const MapEntry* FindMap(const std::string& name) const;
  const ModelEntry* FindModel(const std::string& name) const;

  const std::map<std::string, MapEntry>& maps() const { return maps_; }
  const std::map<std::string, ModelEntry>& models() const { return models_; }

 private:
  Catalog() = default;
  std::map<std::string, MapEntry> maps_;
  std::map<std::string, ModelEntry> models_;
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_CATALOG_H_
