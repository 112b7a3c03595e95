lcplan_library(lcplan_image
  SOURCES image.cc
  DEPS PNG::PNG absl::status absl::strings)
