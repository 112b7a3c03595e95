# Offline tools: lcplan-prep (map bundles, pictures) and lcplan-train (datagen, train, eval).
lcplan_optional_subdirectory(prep)
lcplan_optional_subdirectory(train)
