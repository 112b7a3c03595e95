# The planning library, one static library per module. No gRPC in here.
add_subdirectory(artifact)
add_subdirectory(dynamics)
lcplan_optional_subdirectory(image)
lcplan_optional_subdirectory(map)
lcplan_optional_subdirectory(medial)
lcplan_optional_subdirectory(learn)
lcplan_optional_subdirectory(plan)
