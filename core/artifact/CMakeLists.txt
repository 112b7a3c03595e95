lcplan_library(lcplan_artifact
  SOURCES artifact.cc
  DEPS lcplan_proto absl::status absl::str_format ZLIB::ZLIB)
