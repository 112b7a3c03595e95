# The learned controller: inference (controller, OMPL sampler), data generation, training.
lcplan_library(lcplan_learn
  SOURCES controller.cc ompl_sampler.cc robot_proto.cc datagen.cc network.cc train.cc eval.cc
  DEPS lcplan_dynamics lcplan_artifact lcplan_proto Eigen3::Eigen Threads::Threads
       absl::status absl::statusor absl::strings absl::str_format)
