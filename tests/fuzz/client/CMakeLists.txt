lcplan_fuzzer(experiment-config SOURCES experiment_config_fuzzer.cc DEPS lcplan_experiment
              CORPUS ${LCPLAN_FUZZ_CORPUS}/experiment-config ${PROJECT_SOURCE_DIR}/bench/experiments)
