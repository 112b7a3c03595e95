# Planning: DIRT with blossom expansion, the expansion functions and the learned OMPL control
# sampler (expanders/), OMPL baselines, the factory, problems, and the query / trajectory API of
# lcplan/plan/plan.h.
lcplan_library(lcplan_plan
  SOURCES plan.cc problems.cc scenarios.cc sample.cc warm_start.cc dirt.cc goal.cc params.cc planners.cc
          refine.cc
          world_checker.cc
          expanders/expander.cc expanders/learned_expanders.cc
          expanders/learned_control_sampler.cc
  DEPS lcplan_dynamics lcplan_learn lcplan_bundle lcplan_map lcplan_medial lcplan_scene lcplan_ompl
       absl::status absl::statusor absl::strings absl::str_format)
