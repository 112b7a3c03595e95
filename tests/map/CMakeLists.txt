lcplan_test(grid_map_test SOURCES grid_map_test.cc DEPS lcplan_map)
lcplan_test(distance_field_test SOURCES distance_field_test.cc DEPS lcplan_map)
lcplan_test(collision_test SOURCES collision_test.cc DEPS lcplan_map)
lcplan_test(free_space_test SOURCES free_space_test.cc DEPS lcplan_map)
