# Deployment tests: offline checks of the manifests, compose file, Prometheus config and gRPC
# service config (each proven to bite on a broken copy), make-models.sh's recipe, TLS, the Python
# example client, the README's flags table, and scale-out over three servers. All loopback
# (127.0.0.1), all bounded.
set(DEPLOY_TESTS ${CMAKE_CURRENT_SOURCE_DIR})

foreach(mode manifests prometheus broken)
  add_test(NAME deploy_check_${mode}_test
           COMMAND bash ${DEPLOY_TESTS}/deploy_check_test.sh ${PROJECT_SOURCE_DIR} ${mode})
  set_tests_properties(deploy_check_${mode}_test PROPERTIES TIMEOUT 300 LABELS deploy)
endforeach()

# `make bench`'s runner: per-program and total wall time, and the note on the build type.
add_test(NAME bench_run_test COMMAND bash ${DEPLOY_TESTS}/bench_run_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_run_test PROPERTIES TIMEOUT 30 LABELS deploy)

if(TARGET lcplan-train)
  # make-models.sh's recipe for a robot file (dry run), training progress, eval targets.
  add_test(NAME deploy_make_models_test
           COMMAND bash ${DEPLOY_TESTS}/make_models_test.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(deploy_make_models_test PROPERTIES TIMEOUT 120 LABELS deploy)
endif()

if(TARGET lcplan-server AND TARGET lcplan)
  set(BIN_DIR $<TARGET_FILE_DIR:lcplan-server>)
  add_test(NAME deploy_tls_test
           COMMAND bash ${DEPLOY_TESTS}/tls_test.sh ${BIN_DIR} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/maps)
  set_tests_properties(deploy_tls_test PROPERTIES TIMEOUT 180 LABELS deploy)

  # The TLS overlays' exec probes, run against a server with the overlays' own --tls-* flags.
  add_test(NAME deploy_k8s_tls_probes_test
           COMMAND bash ${DEPLOY_TESTS}/k8s_tls_probes_test.sh ${BIN_DIR} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/maps)
  set_tests_properties(deploy_k8s_tls_probes_test PROPERTIES TIMEOUT 180 LABELS deploy)
  # The Dockerfile's runtime packages against install-deps.sh and what the binaries load.
  add_test(NAME deploy_image_packages_test
           COMMAND /usr/bin/python3 ${DEPLOY_TESTS}/image_packages_test.py ${PROJECT_SOURCE_DIR}
                   ${BIN_DIR})
  set_tests_properties(deploy_image_packages_test PROPERTIES TIMEOUT 120 LABELS deploy)

  add_test(NAME deploy_server_log_test
           COMMAND bash ${DEPLOY_TESTS}/server_log_test.sh ${BIN_DIR} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/maps)
  set_tests_properties(deploy_server_log_test PROPERTIES TIMEOUT 60 LABELS deploy)

  add_test(NAME deploy_python_example_test
           COMMAND bash ${DEPLOY_TESTS}/python_example_test.sh ${BIN_DIR} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/maps)
  set_tests_properties(deploy_python_example_test PROPERTIES TIMEOUT 180 LABELS deploy)
endif()

if(TARGET lcplan-server)
  add_test(NAME deploy_readme_flags_test
           COMMAND /usr/bin/python3 ${DEPLOY_TESTS}/readme_flags_test.py
                   $<TARGET_FILE:lcplan-server> ${PROJECT_SOURCE_DIR}/README.md)
  set_tests_properties(deploy_readme_flags_test PROPERTIES TIMEOUT 30 LABELS deploy)
endif()

if(TARGET lcplan-server AND TARGET lcplan)
  # Three servers and a load run: its timing needs the cores to itself.
  add_test(NAME deploy_scale_out_test
           COMMAND bash ${DEPLOY_TESTS}/scale_out_test.sh $<TARGET_FILE_DIR:lcplan-server>
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/maps)
  set_tests_properties(deploy_scale_out_test PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE LABELS deploy)
endif()
