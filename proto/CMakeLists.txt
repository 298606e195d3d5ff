# rhizo_proto: C++ code generated from proto/rhizo/v1/*.proto (messages + gRPC stubs).
# rhizo_proto_messages has the messages alone (protobuf, no gRPC) for code that only converts.
set(RHIZO_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(RHIZO_PROTO_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${RHIZO_PROTO_GEN}/rhizo/v1 ${RHIZO_PROTO_GEN}/grpc/health/v1)

set(RHIZO_PROTO_MESSAGE_SRCS)
set(RHIZO_PROTO_GRPC_SRCS)
foreach(name jobs service)
    set(gen ${RHIZO_PROTO_GEN}/rhizo/v1/${name})
    set(src ${RHIZO_PROTO_DIR}/rhizo/v1/${name}.proto)
    add_custom_command(
        OUTPUT ${gen}.pb.cc ${gen}.pb.h ${gen}.grpc.pb.cc ${gen}.grpc.pb.h
        COMMAND $<TARGET_FILE:protobuf::protoc> --proto_path=${RHIZO_PROTO_DIR}
                --cpp_out=${RHIZO_PROTO_GEN} --grpc_out=${RHIZO_PROTO_GEN}
                --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin> ${src}
        DEPENDS ${src} ${RHIZO_PROTO_DIR}/rhizo/v1/jobs.proto
        COMMENT "protoc rhizo/v1/${name}.proto")
    list(APPEND RHIZO_PROTO_MESSAGE_SRCS ${gen}.pb.cc)
    list(APPEND RHIZO_PROTO_GRPC_SRCS ${gen}.grpc.pb.cc)
endforeach()

# The standard health-checking protocol (package grpc-proto), for clients that probe rhizod.
set(RHIZO_GRPC_PROTO_DIR /usr/share/grpc-proto CACHE PATH "where grpc-proto's .proto files live")
set(health ${RHIZO_PROTO_GEN}/grpc/health/v1/health)
add_custom_command(
    OUTPUT ${health}.pb.cc ${health}.pb.h ${health}.grpc.pb.cc ${health}.grpc.pb.h
    COMMAND $<TARGET_FILE:protobuf::protoc> --proto_path=${RHIZO_GRPC_PROTO_DIR}
            --cpp_out=${RHIZO_PROTO_GEN} --grpc_out=${RHIZO_PROTO_GEN}
            --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
            ${RHIZO_GRPC_PROTO_DIR}/grpc/health/v1/health.proto
    DEPENDS ${RHIZO_GRPC_PROTO_DIR}/grpc/health/v1/health.proto
    COMMENT "protoc grpc/health/v1/health.proto")
list(APPEND RHIZO_PROTO_GRPC_SRCS ${health}.pb.cc ${health}.grpc.pb.cc)

add_library(rhizo_proto_messages STATIC ${RHIZO_PROTO_MESSAGE_SRCS})
target_include_directories(rhizo_proto_messages SYSTEM PUBLIC ${RHIZO_PROTO_GEN})
target_link_libraries(rhizo_proto_messages PUBLIC protobuf::libprotobuf)

add_library(rhizo_proto STATIC ${RHIZO_PROTO_GRPC_SRCS})
target_link_libraries(rhizo_proto PUBLIC rhizo_proto_messages gRPC::grpc++)
