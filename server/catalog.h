// What the server has loaded: every controller model (*.lcm) and map bundle (*.lcmap) of two
// directories, named by file stem, with the facts ListModels / ListMaps report. Load() builds the
// start-up catalog (strict); Rescan() builds the next one from the directories' current content,
// reusing the previous catalog's unchanged artifacts (the reload on SIGHUP); Rescan() of Empty()
// is the lenient start-up, which skips bad files as a reload does.
//
// Which files are read (CatalogOptions): regular files (after links) whose stem is a valid name
// (server/names.h; others are skipped with a failure naming the file), of at most
// max_artifact_bytes (checked before reading), and, for a symbolic link, only when its target
// lies inside the directory (a link out of it is refused unless allow_links_outside). A file that
// failed is remembered with its stamp and not read again until it changes.
//
// Thread-safety: a Catalog is immutable once built; share it freely (the server hands out
// shared_ptr snapshots, so a plan keeps the artifacts it started with across reloads).
#ifndef LCPLAN_SERVER_CATALOG_H_
#define LCPLAN_SERVER_CATALOG_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/learn/controller.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::server {

// What identifies a file's version: a rescan reloads a file whose size or modification time
// changed since it was loaded.
struct FileStamp {
  std::uintmax_t size_bytes = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const FileStamp&) const = default;
};

// What a catalog reads; the server's come from ServerOptions.
struct CatalogOptions {
  std::uint64_t max_artifact_bytes = std::uint64_t{256} << 20;  // per file
  bool allow_links_outside = false;  // follow links whose target is outside the directory
};

struct MapEntry {
  std::shared_ptr<const bundle::Bundle> bundle;
  v1::MapInfo info;
  FileStamp stamp;
};

struct ModelEntry {
  std::shared_ptr<const learn::Controller> controller;
  v1::ModelInfo info;
  FileStamp stamp;
};

class Catalog;

// What a Rescan() found. `catalog` is null only when a directory could not be read (then
// `failures` holds that error and the previous catalog should stay).
struct RescanResult {
  std::shared_ptr<const Catalog> catalog;
  int loaded = 0;     // new or changed artifacts loaded
  int unchanged = 0;  // reused from the previous catalog
  int removed = 0;    // in the previous catalog, no longer in the directory
  // Each names the file. A file that fails keeps its previous version (if there was one).
  std::vector<absl::Status> model_failures;
  std::vector<absl::Status> map_failures;
  std::vector<absl::Status> directory_failures;
  // Files that failed before and have not changed since: not read again, not in *_failures.
  int still_failing = 0;
};

class Catalog {
 public:
  // Loads every regular file ending in .lcm from `models_dir` and .lcmap from `maps_dir`
  // (non-recursive, sorted by name). Errors: the first artifact that fails to load (its message
  // names the file), a directory that cannot be read, or a directory with no artifact
  // (kFailedPrecondition naming the directory).
  static absl::StatusOr<std::unique_ptr<const Catalog>> Load(const std::string& models_dir,
                                                             const std::string& maps_dir,
                                                             const CatalogOptions& options = {});
  // A catalog with nothing in it (the `previous` of a lenient start-up's Rescan).
  static std::shared_ptr<const Catalog> Empty();

  // The catalog of the directories' current content: every artifact whose file is unchanged
  // (FileStamp) is shared with `previous`, new and changed files are loaded and validated as
  // Load() does; a file that fails to load is skipped (its previous version, if any, stays); a
  // file gone from its directory is dropped. A directory with no artifact gives an empty part
  // (not an error); an unreadable directory gives a null catalog. Slow (loads files): call it off
  // the request path.
  static RescanResult Rescan(const Catalog& previous, const std::string& models_dir,
                             const std::string& maps_dir, const CatalogOptions& options = {});

  // nullptr when unknown.
  const MapEntry* FindMap(const std::string& name) const;
  const ModelEntry* FindModel(const std::string& name) const;

  const std::map<std::string, MapEntry>& maps() const { return maps_; }
  const std::map<std::string, ModelEntry>& models() const { return models_; }
  // Something to plan with: at least one model and one map.
  bool serving() const { return !models_.empty() && !maps_.empty(); }

  // A file that failed to load, by path, with the stamp it had (a rescan reads it again only
  // once the stamp changes) and why.
  struct Failed {
    FileStamp stamp;
    absl::Status status;
  };

 private:
  Catalog() = default;
  std::map<std::string, MapEntry> maps_;
  std::map<std::string, ModelEntry> models_;
  std::map<std::string, Failed> failed_;
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_CATALOG_H_
