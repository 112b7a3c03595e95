lcplan_fuzzer(model-loader SOURCES model_loader_fuzzer.cc DEPS lcplan_learn
              CORPUS ${PROJECT_SOURCE_DIR}/models)
