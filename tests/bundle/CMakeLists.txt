lcplan_test(bundle_test SOURCES bundle_test.cc DEPS lcplan_bundle)
