lcplan_test(plan_test SOURCES plan_test.cc DEPS lcplan_plan lcplan_learn lcplan_bundle TIMEOUT 200 SERIAL)
