# OMPL's benchmark log format, written from plain data (no planning code, no OMPL): what
# lcplan-plan-bench and `lcplan experiment` both link.
lcplan_library(lcplan_ompl_log SOURCES ompl_log.cc DEPS absl::status)
