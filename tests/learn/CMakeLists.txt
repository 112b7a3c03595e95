# Run-time inference; the tests train small models (lcplan_train) to load.
lcplan_test(learn_controller_test SOURCES controller_test.cc DEPS lcplan_learn lcplan_train)
