# handd_proto: C++ code generated from proto/handd/v1/*.proto, the wire contract.
find_package(Protobuf REQUIRED)

file(GLOB handd_proto_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/handd/v1/*.proto)
set(handd_proto_out ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${handd_proto_out}/handd/v1)

set(handd_proto_sources)
set(handd_proto_headers)
foreach(proto IN LISTS handd_proto_files)
    get_filename_component(stem ${proto} NAME_WE)
    set(cc ${handd_proto_out}/handd/v1/${stem}.pb.cc)
    set(h ${handd_proto_out}/handd/v1/${stem}.pb.h)
    # Run protoc with the proto folder as root so includes read "handd/v1/handd.pb.h".
    add_custom_command(
        OUTPUT ${cc} ${h}
        COMMAND protobuf::protoc --cpp_out=${handd_proto_out} -I ${CMAKE_CURRENT_SOURCE_DIR} ${proto}
        DEPENDS ${proto} protobuf::protoc
        COMMENT "protoc ${stem}.proto"
        VERBATIM)
    list(APPEND handd_proto_sources ${cc})
    list(APPEND handd_proto_headers ${h})
endforeach()

add_library(handd_proto STATIC ${handd_proto_sources} ${handd_proto_headers})
# Generated code is not ours to fix: no -Werror on it, headers as system includes.
target_compile_options(handd_proto PRIVATE -Wno-error -w)
target_include_directories(handd_proto SYSTEM PUBLIC ${handd_proto_out})
target_link_libraries(handd_proto PUBLIC protobuf::libprotobuf)
set_target_properties(handd_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
