# A map's preprocessed artifact: grid, distance field, collision checker, free space, medial axis
# and vector fields, with load / save.
lcplan_library(lcplan_bundle
  SOURCES bundle.cc
  DEPS lcplan_map lcplan_medial lcplan_artifact lcplan_proto absl::status absl::statusor
       absl::strings)
