#include "lcplan/bundle/bundle.h"

#include <chrono>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::bundle {

using map::CollisionChecker;
using map::CollisionOptions;
using map::DistanceField;
using map::FreeSpace;
using map::GridMap;
using map::kMaxMapDimensionCells;
namespace {

absl::string_view Sv(std::string_view s) { return absl::string_view(s.data(), s.size()); }

absl::Status Malformed(std::string_view source, std::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(Sv(source), ": malformed map bundle: ", Sv(what)));
}

std::string Msg(const absl::Status& s) { return std::string(s.message()); }

template <typename Repeated>
std::vector<float> CopyFloats(const Repeated& r) {
  return std::vector<float>(r.begin(), r.end());
}

}  // namespace

Bundle::Bundle(GridMap map, DistanceField field, medial::MedialGraph graph,
               medial::RepulsiveField repulsive, const BundleOptions& options,
               const BundleRuntimeOptions& runtime, double build_elapsed_s)
    : map_(std::move(map)),
      field_(std::move(field)),
      graph_(std::move(graph)),
      repulsive_(std::move(repulsive)),
      options_(options),
      build_elapsed_s_(build_elapsed_s),
      free_space_(FreeSpace::Compute(field_, options.radius_m)) {
  CollisionOptions collision = runtime.collision;
  collision.radius_m = options.radius_m;
  checker_ = std::make_unique<CollisionChecker>(field_, collision);
  fields_ =
      std::make_unique<medial::VectorFields>(map_, field_, graph_, repulsive_, runtime.fields);
}

absl::StatusOr<std::shared_ptr<const Bundle>> Bundle::Build(GridMap map,
                                                            const BundleOptions& options,
                                                            const BundleRuntimeOptions& runtime) {
  if (!std::isfinite(options.radius_m) || options.radius_m <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("radius_m must be positive, got ", options.radius_m));
  }
  const auto t0 = std::chrono::steady_clock::now();
  BundleOptions opts = options;
  opts.medial.radius_m = options.radius_m;
  DistanceField field = DistanceField::Compute(map);
  medial::MedialGraph graph = medial::MedialGraph::Build(map, field, opts.medial);
  medial::RepulsiveField repulsive = medial::ComputeRepulsiveField(field);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::shared_ptr<const Bundle>(new Bundle(std::move(map), std::move(field),
                                                  std::move(graph), std::move(repulsive), opts,
                                                  runtime, elapsed));
}

void Bundle::ToProto(v1::MapBundle* p) const {
  p->Clear();
  p->set_name(map_.name());
  p->set_source_file(options_.source_file);
  p->set_source_sha256(options_.source_sha256);
  p->set_width_cells(map_.width());
  p->set_height_cells(map_.height());
  p->set_resolution_m(map_.resolution_m());
  p->set_origin_x_m(map_.origin().x_m);
  p->set_origin_y_m(map_.origin().y_m);
  p->set_radius_m(options_.radius_m);
  p->set_occupancy(std::string(map_.occupancy().begin(), map_.occupancy().end()));
  p->mutable_clearance_m()->Add(field_.clearance().begin(), field_.clearance().end());
  p->set_obstacle_model(v1::OBSTACLE_MODEL_SQUARES);
  p->mutable_repulsive_x()->Add(repulsive_.x.begin(), repulsive_.x.end());
  p->mutable_repulsive_y()->Add(repulsive_.y.begin(), repulsive_.y.end());
  v1::MedialAxis* ma = p->mutable_medial_axis();
  ma->mutable_nodes()->Reserve(static_cast<int>(graph_.node_count()));
  for (const medial::MedialNode& n : graph_.nodes()) {
    v1::MedialNode* out = ma->add_nodes();
    out->set_cell(n.cell);
    out->set_x_m(n.x_m);
    out->set_y_m(n.y_m);
    out->set_clearance_m(n.clearance_m);
  }
  ma->mutable_edges()->Reserve(static_cast<int>(graph_.edge_count()));
  for (const medial::MedialEdge& e : graph_.edges()) {
    v1::MedialEdge* out = ma->add_edges();
    out->set_from(e.from);
    out->set_to(e.to);
    out->set_length_m(e.length_m);
  }
  const medial::MedialOptions& mo = graph_.options();
  ma->set_min_spur_length_m(mo.min_spur_length_m);
  ma->set_spur_clearance_factor(mo.spur_clearance_factor);
  ma->set_min_feature_separation_cells(mo.min_feature_separation_cells);
  ma->set_min_component_nodes(static_cast<uint32_t>(mo.min_component_nodes));
  p->set_free_cells(map_.free_cells());
  p->set_build_elapsed_s(build_elapsed_s_);
}

absl::Status Bundle::Save(const std::string& path) const {
  v1::MapBundle proto;
  ToProto(&proto);
  return artifact::WriteArtifact(path, proto);
}

absl::StatusOr<std::shared_ptr<const Bundle>> Bundle::FromProto(
    const v1::MapBundle& p, std::string_view source, const BundleRuntimeOptions& runtime) {
  if (p.name().empty()) return Malformed(source, "field name is empty");
  if (p.obstacle_model() != v1::OBSTACLE_MODEL_SQUARES) {
    return absl::FailedPreconditionError(absl::StrCat(
        Sv(source), ": obstacle_model ", static_cast<int>(p.obstacle_model()),
        " is not squares (a bundle from an older lcplan-prep, whose clearances treat blocked cells "
        "as inscribed discs); rebuild it with `lcplan-prep bundle`"));
  }
  const uint32_t w = p.width_cells(), h = p.height_cells();
  if (w < 1 || h < 1 || w > static_cast<uint32_t>(kMaxMapDimensionCells) ||
      h > static_cast<uint32_t>(kMaxMapDimensionCells)) {
    return Malformed(source, absl::StrCat("width_cells x height_cells = ", w, "x", h,
                                          " outside [1, ", kMaxMapDimensionCells, "]"));
  }
  if (!std::isfinite(p.resolution_m()) || p.resolution_m() <= 0.0) {
    return Malformed(source, absl::StrCat("resolution_m = ", p.resolution_m()));
  }
  if (!std::isfinite(p.radius_m()) || p.radius_m() <= 0.0) {
    return Malformed(source, absl::StrCat("radius_m = ", p.radius_m()));
  }
  const size_t cells = static_cast<size_t>(w) * h;
  auto check_size = [&](std::string_view field, size_t size) -> absl::Status {
    if (size == cells) return absl::OkStatus();
    return Malformed(source, absl::StrCat("field ", Sv(field), " has ", size, " entries, expected ",
                                          cells, " (", w, "x", h, ")"));
  };
  for (const auto& [field, size] :
       {std::pair<std::string_view, size_t>{"occupancy", p.occupancy().size()},
        {"clearance_m", static_cast<size_t>(p.clearance_m_size())},
        {"repulsive_x", static_cast<size_t>(p.repulsive_x_size())},
        {"repulsive_y", static_cast<size_t>(p.repulsive_y_size())}}) {
    if (absl::Status s = check_size(field, size); !s.ok()) return s;
  }
  std::vector<uint8_t> occupancy(p.occupancy().begin(), p.occupancy().end());
  for (size_t i = 0; i < cells; ++i) {
    if (occupancy[i] > 1) {
      return Malformed(source, absl::StrCat("occupancy[", i, "] = ", occupancy[i]));
    }
  }
  for (size_t i = 0; i < cells; ++i) {
    const float x = p.repulsive_x(static_cast<int>(i)), y = p.repulsive_y(static_cast<int>(i));
    if (!std::isfinite(x) || !std::isfinite(y) || x * x + y * y > 1.01f) {
      return Malformed(source, absl::StrCat("repulsive vector ", i, " is not a unit vector"));
    }
  }
  absl::StatusOr<GridMap> map =
      GridMap::Create(p.name(), static_cast<int>(w), static_cast<int>(h), p.resolution_m(),
                      std::move(occupancy), map::MapOrigin{p.origin_x_m(), p.origin_y_m()});
  if (!map.ok()) return Malformed(source, Msg(map.status()));
  absl::StatusOr<DistanceField> field =
      DistanceField::FromClearance(map->frame(), CopyFloats(p.clearance_m()));
  if (!field.ok()) return Malformed(source, Msg(field.status()));

  const v1::MedialAxis& ma = p.medial_axis();
  BundleOptions options;
  options.radius_m = p.radius_m();
  options.source_file = p.source_file();
  options.source_sha256 = p.source_sha256();
  options.medial.radius_m = p.radius_m();
  options.medial.min_spur_length_m = ma.min_spur_length_m();
  options.medial.spur_clearance_factor = ma.spur_clearance_factor();
  options.medial.min_feature_separation_cells = ma.min_feature_separation_cells();
  options.medial.min_component_nodes = static_cast<int>(ma.min_component_nodes());
  std::vector<medial::MedialNode> nodes;
  nodes.reserve(ma.nodes_size());
  for (const v1::MedialNode& n : ma.nodes()) {
    nodes.push_back(medial::MedialNode{n.cell(), static_cast<float>(n.x_m()),
                                       static_cast<float>(n.y_m()),
                                       static_cast<float>(n.clearance_m())});
  }
  std::vector<medial::MedialEdge> edges;
  edges.reserve(ma.edges_size());
  for (const v1::MedialEdge& e : ma.edges()) {
    edges.push_back(medial::MedialEdge{e.from(), e.to(), static_cast<float>(e.length_m())});
  }
  absl::StatusOr<medial::MedialGraph> graph =
      medial::MedialGraph::FromParts(*map, std::move(nodes), std::move(edges), options.medial);
  if (!graph.ok()) return Malformed(source, Msg(graph.status()));
  medial::RepulsiveField repulsive{CopyFloats(p.repulsive_x()), CopyFloats(p.repulsive_y())};
  return std::shared_ptr<const Bundle>(new Bundle(*std::move(map), *std::move(field),
                                                  *std::move(graph), std::move(repulsive), options,
                                                  runtime, p.build_elapsed_s()));
}

absl::StatusOr<std::shared_ptr<const Bundle>> LoadBundle(const std::string& path,
                                                         const BundleRuntimeOptions& runtime) {
  v1::MapBundle proto;
  if (absl::Status s = artifact::ReadArtifact(path, &proto); !s.ok()) return s;
  return Bundle::FromProto(proto, path, runtime);
}

absl::StatusOr<std::shared_ptr<const Bundle>> DecodeBundle(std::string_view bytes,
                                                           std::string_view name,
                                                           const BundleRuntimeOptions& runtime) {
  v1::MapBundle proto;
  if (absl::Status s = artifact::DecodeArtifact(bytes, name, &proto); !s.ok()) return s;
  return Bundle::FromProto(proto, name, runtime);
}

}  // namespace lcplan::bundle
