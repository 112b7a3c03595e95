lcplan_library(lcplan_map
  SOURCES grid_map.cc distance_field.cc collision.cc free_space.cc cost_to_go.cc
  DEPS lcplan_dynamics absl::status absl::statusor absl::strings absl::str_format)
