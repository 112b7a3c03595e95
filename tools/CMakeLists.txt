# Offline tools: lcplan-prep (map bundles, pictures) and lcplan-train (datagen, train, eval).
add_subdirectory(prep)
add_subdirectory(train)
