// The map bundle: everything the planner needs about one city map, prepared offline by
// `lcplan-prep bundle` and loaded by the server — the grid, the distance field (clearance), the
// robot's collision checker and free-space components, the medial-axis graph, the repulsive field
// and the vector fields (per-goal attractive fields computed on request and cached).
//
// On disk: one lcplan.v1.MapBundle (proto/lcplan/v1/artifacts.proto) in an artifact envelope
// (core/artifact: magic, format version, CRC-32, size). LoadBundle validates every field (sizes,
// ranges, graph indices) so a wrong version, bad checksum, truncated or malformed bundle is a
// clear error that starts with the file's path, never a crash.
//
// Thread-safety: a Bundle is immutable after construction apart from the goal cache inside
// fields(), which is mutex-guarded: share one std::shared_ptr<const Bundle> among any number of
// threads. Bundles are neither copyable nor movable (members point at each other).
#ifndef LCPLAN_BUNDLE_BUNDLE_H_
#define LCPLAN_BUNDLE_BUNDLE_H_

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lcplan/map/collision.h"
#include "lcplan/map/distance_field.h"
#include "lcplan/map/free_space.h"
#include "lcplan/map/grid_map.h"
#include "lcplan/medial/medial_axis.h"
#include "lcplan/medial/vector_field.h"

namespace lcplan::v1 {
class MapBundle;
}

namespace lcplan::bundle {

// Where `make build` writes the shipped maps' bundles (deploy/bundle-maps.sh), relative to the
// repository root: the default --maps directory of the server and the bench programs.
inline constexpr char kDefaultBundleDir[] = "build/maps";

struct BundleOptions {
  // Robot disc radius the bundle is prepared for, metres (copied into medial.radius_m).
  double radius_m = 0.3;
  medial::MedialOptions medial;
  // Provenance recorded in the bundle (lcplan-prep fills them).
  std::string source_file;
  std::string source_sha256;
};

// Online-only settings (not stored in the bundle): the vector fields and collision details.
struct BundleRuntimeOptions {
  medial::VectorFieldOptions fields;
  // path_deviation_m / min_piece_fraction of the checker; radius_m is always the bundle's.
  map::CollisionOptions collision;
};

class Bundle {
 public:
  Bundle(const Bundle&) = delete;
  Bundle& operator=(const Bundle&) = delete;

  // Computes everything from a map. Errors: kInvalidArgument (radius not positive/finite).
  static absl::StatusOr<std::shared_ptr<const Bundle>> Build(
      map::GridMap map, const BundleOptions& options, const BundleRuntimeOptions& runtime = {});
  // From a stored message; `source` (a path) starts every error message.
  static absl::StatusOr<std::shared_ptr<const Bundle>> FromProto(
      const v1::MapBundle& proto, std::string_view source,
      const BundleRuntimeOptions& runtime = {});
  void ToProto(v1::MapBundle* proto) const;
  // Writes the artifact (atomic rename). Errors name the path.
  absl::Status Save(const std::string& path) const;

  const std::string& name() const { return map_.name(); }
  const map::GridMap& map() const { return map_; }
  double resolution_m() const { return map_.resolution_m(); }
  double radius_m() const { return options_.radius_m; }
  const BundleOptions& options() const { return options_; }
  const map::DistanceField& distance_field() const { return field_; }
  const map::CollisionChecker& collision() const { return *checker_; }
  const map::FreeSpace& free_space() const { return free_space_; }
  const medial::MedialGraph& medial_axis() const { return graph_; }
  const medial::RepulsiveField& repulsive() const { return repulsive_; }
  const medial::VectorFields& fields() const { return *fields_; }
  // Seconds the offline build took (stored in the bundle).
  double build_elapsed_s() const { return build_elapsed_s_; }

 private:
  Bundle(map::GridMap map, map::DistanceField field, medial::MedialGraph graph,
         medial::RepulsiveField repulsive, const BundleOptions& options,
         const BundleRuntimeOptions& runtime, double build_elapsed_s);

  map::GridMap map_;
  map::DistanceField field_;
  medial::MedialGraph graph_;
  medial::RepulsiveField repulsive_;
  BundleOptions options_;
  double build_elapsed_s_;
  map::FreeSpace free_space_;
  std::unique_ptr<map::CollisionChecker> checker_;
  std::unique_ptr<medial::VectorFields> fields_;
};

// Reads and validates a bundle file (errors start with the path; codes as in
// lcplan/artifact/artifact.h, kInvalidArgument for malformed contents).
absl::StatusOr<std::shared_ptr<const Bundle>> LoadBundle(const std::string& path,
                                                         const BundleRuntimeOptions& runtime = {});
// Same from bytes of a whole file (fuzzing, tests); `name` stands for the path.
absl::StatusOr<std::shared_ptr<const Bundle>> DecodeBundle(
    std::string_view bytes, std::string_view name, const BundleRuntimeOptions& runtime = {});

}  // namespace lcplan::bundle

#endif  // LCPLAN_BUNDLE_BUNDLE_H_
