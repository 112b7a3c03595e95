lcplan_library(lcplan_image
  SOURCES image.cc
  DEPS PkgConfig::CAIRO absl::status absl::strings)
