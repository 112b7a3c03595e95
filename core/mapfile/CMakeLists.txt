# Map files robots have (ROS map_server YAML + PGM/PNG, plain occupancy images, MovingAI .map)
# read into core/map's GridMap. libpng decodes PNG; yaml-cpp reads the map_server YAML.
lcplan_library(lcplan_mapfile
  SOURCES map_file.cc image.cc ros_yaml.cc
  DEPS lcplan_map PNG::PNG yaml-cpp absl::status absl::statusor absl::strings)
