lcplan_test(scene_test SOURCES scene_test.cc DEPS lcplan_scene TIMEOUT 120)
