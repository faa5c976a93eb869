# handd_proto: the C++ code generated from proto/handd/v1/*.proto, the wire contract; part of
# handd_wire (wire/), which is what targets link. protobuf_generate names the outputs by the
# protos' paths from this folder, so they are included as "handd/v1/handd.pb.h".
find_package(Protobuf REQUIRED)

file(GLOB handd_proto_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/handd/v1/*.proto)
set(handd_proto_out ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${handd_proto_out})

# Generated code is not ours to fix: no warnings on it, its headers system includes.
add_library(handd_proto STATIC)
protobuf_generate(TARGET handd_proto LANGUAGE cpp PROTOS ${handd_proto_files}
    PROTOC_OUT_DIR ${handd_proto_out})
target_compile_options(handd_proto PRIVATE -w)
# Nor is it ours to sanitise: in the ASan + UBSan build it compiled in 23 s instead of 5, and
# libprotobuf, which does the parsing it calls, is not instrumented either. ThreadSanitizer
# keeps it, for the races on messages that threads share.
if(HANDD_SANITIZE)
    target_compile_options(handd_proto PRIVATE -fno-sanitize=address,undefined)
endif()
target_include_directories(handd_proto SYSTEM PUBLIC ${handd_proto_out})
target_link_libraries(handd_proto PUBLIC protobuf::libprotobuf)
set_target_properties(handd_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
