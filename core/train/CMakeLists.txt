# Offline only: control dataset generation, MLP training, evaluation (lcplan-train and tests).
lcplan_library(lcplan_train
  SOURCES datagen.cc network.cc train.cc eval.cc robot_file.cc
  DEPS lcplan_learn lcplan_stats lcplan_sync lcplan_dynamics lcplan_proto Eigen3::Eigen Threads::Threads
       absl::status absl::statusor absl::strings absl::str_format
       yaml-cpp)
