# Generated Protobuf/gRPC code, in two targets:
#   lcplan_proto  messages of planner.proto and artifacts.proto (libprotobuf only; core may use it)
#   lcplan_grpc   the Planner service stubs (gRPC; server and client only, never core)
set(LCPLAN_PROTO_FILES lcplan/v1/planner.proto lcplan/v1/artifacts.proto)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${GEN_DIR})
find_program(GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)

set(PROTO_SRCS "")
set(PROTO_HDRS "")
foreach(proto ${LCPLAN_PROTO_FILES})
  get_filename_component(stem ${proto} NAME_WE)
  get_filename_component(dir ${proto} DIRECTORY)
  set(cc ${GEN_DIR}/${dir}/${stem}.pb.cc)
  set(h ${GEN_DIR}/${dir}/${stem}.pb.h)
  add_custom_command(
    OUTPUT ${cc} ${h}
    COMMAND protobuf::protoc --cpp_out=${GEN_DIR} -I ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    COMMENT "protoc ${proto}")
  list(APPEND PROTO_SRCS ${cc})
  list(APPEND PROTO_HDRS ${h})
endforeach()

add_library(lcplan_proto STATIC ${PROTO_SRCS} ${PROTO_HDRS})
target_include_directories(lcplan_proto SYSTEM PUBLIC ${GEN_DIR})
target_link_libraries(lcplan_proto PUBLIC protobuf::libprotobuf)
target_compile_features(lcplan_proto PUBLIC cxx_std_20)

set(GRPC_CC ${GEN_DIR}/lcplan/v1/planner.grpc.pb.cc)
set(GRPC_H ${GEN_DIR}/lcplan/v1/planner.grpc.pb.h)
add_custom_command(
  OUTPUT ${GRPC_CC} ${GRPC_H}
  COMMAND protobuf::protoc --grpc_out=${GEN_DIR} --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN}
          -I ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/lcplan/v1/planner.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcplan/v1/planner.proto
  COMMENT "grpc_cpp_plugin planner.proto")
add_library(lcplan_grpc STATIC ${GRPC_CC} ${GRPC_H})
target_link_libraries(lcplan_grpc PUBLIC lcplan_proto gRPC::grpc++)
