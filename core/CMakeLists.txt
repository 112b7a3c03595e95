# The planning library, one static library per module (which module uses which: README.md,
# "Layout"). No gRPC in here.
add_subdirectory(artifact)
add_subdirectory(dynamics)
add_subdirectory(image)
add_subdirectory(jsonl)
add_subdirectory(map)
add_subdirectory(mapfile)
add_subdirectory(medial)
add_subdirectory(bundle)
add_subdirectory(learn)
add_subdirectory(train)
add_subdirectory(plan)
add_subdirectory(stats)
