lcplan_test(dynamics_test SOURCES dynamics_test.cc DEPS lcplan_dynamics)
lcplan_test(ompl_space_test SOURCES ompl_space_test.cc DEPS lcplan_dynamics)
