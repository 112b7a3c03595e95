# What a request adds to the map for one plan: obstacles in space and time and an occupancy
# patch, with the space-time step check the planners and the validator share.
lcplan_library(lcplan_scene
  SOURCES scene.cc validate.cc geometry.cc
  DEPS lcplan_dynamics absl::status absl::statusor absl::strings absl::str_format)
