# A real lcplan-server on loopback TCP (127.0.0.1, a free port) with one model and one map, plus
# helpers to make valid requests on that map: the fixture of the end-to-end tests and of
# lcplan-bench-server.
add_library(lcplan_loopback_server STATIC loopback_server.cc)
target_include_directories(lcplan_loopback_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lcplan_loopback_server PUBLIC lcplan_server lcplan_plan)
lcplan_target_defaults(lcplan_loopback_server)

# A building floor plan in the ROS map_server format (PGM, PNG, YAML), generated at test time.
add_library(lcplan_building_map STATIC building_map.cc)
target_include_directories(lcplan_building_map PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lcplan_building_map PUBLIC PNG::PNG)
lcplan_target_defaults(lcplan_building_map)
