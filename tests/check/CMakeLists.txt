# The independent trajectory checker (client/check): unit tests on hand-made grids, and every
# planner's trajectories for both robots re-checked with it.
lcplan_test(trajectory_check_test SOURCES trajectory_check_test.cc DEPS lcplan_trajectory_check
            TIMEOUT 60)
lcplan_test(independent_check_test SOURCES independent_check_test.cc
            DEPS lcplan_trajectory_check lcplan_plan lcplan_bundle lcplan_learn TIMEOUT 300)
