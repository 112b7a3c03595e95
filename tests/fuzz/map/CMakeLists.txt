lcplan_fuzzer(lcplan-fuzz-map-parser SOURCES map_parser_fuzzer.cc DEPS lcplan_map)
lcplan_fuzzer(lcplan-fuzz-bundle-loader SOURCES bundle_loader_fuzzer.cc DEPS lcplan_bundle)
