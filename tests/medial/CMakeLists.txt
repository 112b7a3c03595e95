lcplan_test(medial_axis_test SOURCES medial_axis_test.cc DEPS lcplan_medial)
lcplan_test(vector_field_test SOURCES vector_field_test.cc DEPS lcplan_bundle)
