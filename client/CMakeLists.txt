# lcplan: the thin client. It depends on the generated proto code (lcplan_grpc and the gRPC
# health stubs generated here from Debian's grpc-proto) and CLI11; --png also uses core/image and
# core/mapfile's map readers (nothing of the planning core); --obstacles yaml-cpp; --check the
# independent checker (check/).
set(HEALTH_PROTO_DIR /usr/share/grpc-proto)
set(HEALTH_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(HEALTH_SRCS ${HEALTH_GEN_DIR}/grpc/health/v1/health.pb.cc
                ${HEALTH_GEN_DIR}/grpc/health/v1/health.grpc.pb.cc)
file(MAKE_DIRECTORY ${HEALTH_GEN_DIR})
add_custom_command(
  OUTPUT ${HEALTH_SRCS} ${HEALTH_GEN_DIR}/grpc/health/v1/health.pb.h
         ${HEALTH_GEN_DIR}/grpc/health/v1/health.grpc.pb.h
  COMMAND protobuf::protoc --cpp_out=${HEALTH_GEN_DIR} --grpc_out=${HEALTH_GEN_DIR}
          --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN} -I ${HEALTH_PROTO_DIR}
          ${HEALTH_PROTO_DIR}/grpc/health/v1/health.proto
  DEPENDS ${HEALTH_PROTO_DIR}/grpc/health/v1/health.proto
  COMMENT "protoc grpc/health/v1/health.proto")
add_library(lcplan_health_grpc STATIC ${HEALTH_SRCS})
target_include_directories(lcplan_health_grpc SYSTEM PUBLIC ${HEALTH_GEN_DIR})
target_link_libraries(lcplan_health_grpc PUBLIC gRPC::grpc++ protobuf::libprotobuf)

# The default service config is deploy/service-config.json, compiled in (reconfigured on change).
set(SERVICE_CONFIG_JSON ${PROJECT_SOURCE_DIR}/deploy/service-config.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SERVICE_CONFIG_JSON})
file(READ ${SERVICE_CONFIG_JSON} LCPLAN_SERVICE_CONFIG_JSON)
configure_file(default_service_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/gen/client/default_service_config.h
               @ONLY)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(lcplan_client STATIC channel.cc commands.cc draw.cc draw_scene.cc json.cc load.cc plan_check.cc
                                 requests.cc scene.cc stats.cc)

# `lcplan drive` and `lcplan drive-scenarios`: the closed loop through the server, its simulated
# robot (its own integrator, no core/dynamics), the animation (SVG text) and the generator.
add_library(lcplan_drive STATIC drive/animation.cc drive/command.cc drive/drive.cc
                                drive/generate.cc drive/robot.cc drive/scenario.cc)
target_link_libraries(lcplan_drive PUBLIC lcplan_client lcplan_trajectory_check)
lcplan_target_defaults(lcplan_drive)
target_include_directories(lcplan_client PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(lcplan_client PUBLIC lcplan_grpc lcplan_health_grpc gRPC::grpc++
                                           lcplan_image lcplan_mapfile lcplan_stats lcplan_sync
                                           lcplan_trajectory_check yaml-cpp lcplan_jsonl
                                           nlohmann_json::nlohmann_json Threads::Threads)
lcplan_target_defaults(lcplan_client)

# The independent trajectory checker: standard library only (no planning code), so that the client
# and the tests can both use it.
add_library(lcplan_trajectory_check STATIC check/trajectory_check.cc)
target_include_directories(lcplan_trajectory_check PUBLIC ${PROJECT_SOURCE_DIR})
lcplan_target_defaults(lcplan_trajectory_check)

# `lcplan experiment`: configs (yaml-cpp), results (nlohmann-json), the report's aggregation.
add_library(lcplan_experiment STATIC experiment/aggregate.cc experiment/config.cc
                                     experiment/ompl_log.cc experiment/progress.cc
                                     experiment/report.cc experiment/results.cc experiment/run.cc)
target_include_directories(lcplan_experiment PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(
  lcplan_experiment PRIVATE
  LCPLAN_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/bench/experiments/plot_experiment.py")
target_link_libraries(lcplan_experiment PUBLIC lcplan_client lcplan_trajectory_check lcplan_ompl_log
                                               lcplan_stats yaml-cpp nlohmann_json::nlohmann_json)
lcplan_target_defaults(lcplan_experiment)

# `lcplan web`: the page (client/web/page/, compiled in by web/embed.cmake) and its JSON API over
# cpp-httplib (Debian libcpp-httplib-dev), translated to gRPC calls of the one configured server.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(WEB_PAGE_FILES index.html style.css common.js plan.js results.js)
set(WEB_PAGE_PATHS ${WEB_PAGE_FILES})
list(TRANSFORM WEB_PAGE_PATHS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/web/page/)
string(REPLACE ";" "," WEB_PAGE_LIST "${WEB_PAGE_FILES}")
set(WEB_ASSETS_CC ${CMAKE_CURRENT_BINARY_DIR}/gen/client/web/assets.cc)
add_custom_command(
  OUTPUT ${WEB_ASSETS_CC}
  COMMAND ${CMAKE_COMMAND} -DOUT=${WEB_ASSETS_CC} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/web/page
          -DFILES=${WEB_PAGE_LIST} -P ${CMAKE_CURRENT_SOURCE_DIR}/web/embed.cmake
  DEPENDS ${WEB_PAGE_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/web/embed.cmake
  COMMENT "embed the lcplan web page" VERBATIM)
add_library(lcplan_web STATIC web/api.cc web/web.cc ${WEB_ASSETS_CC})
target_link_libraries(lcplan_web PUBLIC lcplan_client lcplan_experiment PkgConfig::HTTPLIB)
lcplan_target_defaults(lcplan_web)

lcplan_executable(lcplan SOURCES main.cc DEPS lcplan_client lcplan_drive lcplan_experiment lcplan_web
                                      CLI11::CLI11)
# The report's plot script goes next to the client, where an installed or containerised lcplan
# finds it (report.h FindPlotScript).
add_custom_command(TARGET lcplan POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different
                           ${PROJECT_SOURCE_DIR}/bench/experiments/plot_experiment.py
                           $<TARGET_FILE_DIR:lcplan>/plot_experiment.py)
