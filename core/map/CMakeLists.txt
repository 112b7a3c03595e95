lcplan_library(lcplan_map
  SOURCES grid_map.cc distance_field.cc collision.cc free_space.cc
  DEPS lcplan_dynamics absl::status absl::statusor absl::strings absl::str_format)

# The map bundle (header lcplan/map/bundle.h) sits on top of core/medial, so it is its own target.
lcplan_library(lcplan_bundle
  SOURCES bundle.cc
  DEPS lcplan_map lcplan_medial lcplan_artifact lcplan_proto)
