lcplan_test(plan_test SOURCES plan_test.cc DEPS lcplan_plan lcplan_train lcplan_bundle TIMEOUT 200 SERIAL)
lcplan_test(plan_learned_control_sampler_test SOURCES learned_control_sampler_test.cc
            DEPS lcplan_plan lcplan_train)
lcplan_test(plan_dead_end_test SOURCES dead_end_test.cc DEPS lcplan_plan lcplan_learn lcplan_bundle
            TIMEOUT 200)
lcplan_test(plan_sample_test SOURCES sample_test.cc DEPS lcplan_plan TIMEOUT 60)
lcplan_test(plan_heuristic_test SOURCES heuristic_test.cc DEPS lcplan_plan TIMEOUT 60)
lcplan_test(plan_obstacles_test SOURCES obstacles_test.cc DEPS lcplan_plan lcplan_learn lcplan_bundle lcplan_scene
            TIMEOUT 300)
lcplan_test(plan_warm_start_test SOURCES warm_start_test.cc DEPS lcplan_plan lcplan_learn lcplan_bundle lcplan_scene
            TIMEOUT 200)
lcplan_test(plan_refine_test SOURCES refine_test.cc DEPS lcplan_plan TIMEOUT 120)
