lcplan_library(lcplan_dynamics
  SOURCES dynamics.cc ompl_space.cc
  DEPS lcplan_ompl)
