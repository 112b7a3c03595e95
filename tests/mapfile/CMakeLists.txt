lcplan_test(map_file_test SOURCES map_file_test.cc DEPS lcplan_mapfile lcplan_bundle PNG::PNG)
