# The learned controller at run time: model loading and inference (what the server links).
lcplan_library(lcplan_learn
  SOURCES controller.cc features.cc robot_proto.cc
  DEPS lcplan_dynamics lcplan_artifact lcplan_proto Eigen3::Eigen
       absl::status absl::statusor absl::strings absl::str_format)
