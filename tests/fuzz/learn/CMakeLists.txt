lcplan_fuzzer(model-loader SOURCES model_loader_fuzzer.cc DEPS lcplan_learn
              CORPUS ${LCPLAN_FUZZ_CORPUS}/model-loader ${PROJECT_SOURCE_DIR}/models)
