# lcplan (client) tests: unit tests of its pieces, and the binary against loopback servers.
lcplan_test(client_unit_test SOURCES client_unit_test.cc DEPS lcplan_client TIMEOUT 60)
# The --png picture rendered and read back: caption, legend, unknown cells, map size check.
lcplan_test(client_draw_test SOURCES draw_test.cc DEPS lcplan_client TIMEOUT 60)
lcplan_test(client_e2e_test SOURCES client_e2e_test.cc
            DEPS lcplan_loopback_server lcplan_client TIMEOUT 120)
add_dependencies(client_e2e_test lcplan)
lcplan_test(experiment_test SOURCES experiment_test.cc DEPS lcplan_experiment TIMEOUT 60)
if(TARGET lcplan-server)
  add_test(NAME experiment_e2e_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiment_e2e_test.sh
                   $<TARGET_FILE_DIR:lcplan> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/maps)
  set_tests_properties(experiment_e2e_test PROPERTIES TIMEOUT 180)
endif()
# The report's plot script: both figures written, the paths figure readable (issue 34).
add_test(NAME plot_experiment_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_experiment_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_experiment_test PROPERTIES TIMEOUT 60 LABELS client)
# The request's world on the client side: obstacle files, the occupancy patch, the conversion for
# --check; and the independent checker's space-time checks against a brute force.
lcplan_test(client_scene_test SOURCES client_scene_test.cc DEPS lcplan_client LABELS client TIMEOUT 60)
lcplan_test(obstacle_check_test SOURCES obstacle_check_test.cc DEPS lcplan_trajectory_check LABELS client
            TIMEOUT 120)
# Hardening (issue 33): robot names in report paths, ROS `image:` files, the plot script's place.
lcplan_test(client_files_hardening_test SOURCES files_hardening_test.cc
            DEPS lcplan_experiment lcplan_mapfile TIMEOUT 60)
add_dependencies(client_files_hardening_test lcplan)
# `lcplan drive`: its pieces without a server, and the closed loop against a loopback server.
lcplan_test(drive_test SOURCES drive_test.cc DEPS lcplan_drive TIMEOUT 60)
lcplan_test(drive_e2e_test SOURCES drive_e2e_test.cc DEPS lcplan_loopback_server lcplan_client
            TIMEOUT 240)
add_dependencies(drive_e2e_test lcplan)
# `lcplan web`: its helpers, and its HTTP API against a loopback server (issue 28).
lcplan_test(client_web_test SOURCES web_test.cc DEPS lcplan_loopback_server lcplan_web TIMEOUT 120)
