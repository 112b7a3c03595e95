lcplan_fuzzer(ros-map SOURCES ros_map_fuzzer.cc DEPS lcplan_mapfile
              CORPUS ${LCPLAN_FUZZ_CORPUS}/ros-map)
