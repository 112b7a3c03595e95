lcplan_fuzzer(map-parser SOURCES map_parser_fuzzer.cc DEPS lcplan_map
              CORPUS ${LCPLAN_FUZZ_CORPUS}/map-parser ${PROJECT_SOURCE_DIR}/data/maps)
lcplan_fuzzer(bundle-loader SOURCES bundle_loader_fuzzer.cc DEPS lcplan_bundle
              CORPUS ${LCPLAN_FUZZ_CORPUS}/bundle-loader)
