lcplan_library(lcplan_medial
  SOURCES medial_axis.cc vector_field.cc
  DEPS lcplan_map lcplan_sync absl::status absl::statusor absl::strings)
