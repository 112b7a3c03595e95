lcplan_executable(lcplan-train
  SOURCES main.cc datagen_cmd.cc train_cmd.cc eval_cmd.cc robot_cmd.cc plot.cc
  DEPS lcplan_train lcplan_learn lcplan_image lcplan_artifact lcplan_stats CLI11::CLI11 absl::str_format
       absl::strings lcplan_jsonl)
