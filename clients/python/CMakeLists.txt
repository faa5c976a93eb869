# The Python client package: handd_client from this folder plus the handd_pb2 module that
# protoc generates from proto/handd/v1/handd.proto, assembled in the build tree so that
# PYTHONPATH=<build>/clients/python imports it (python3-protobuf from Debian at run time).
find_package(Protobuf REQUIRED)

set(python_out ${CMAKE_CURRENT_BINARY_DIR})
set(proto_file ${PROJECT_SOURCE_DIR}/proto/handd/v1/handd.proto)
set(pb2 ${python_out}/handd_client/handd_pb2.py)
add_custom_command(
    OUTPUT ${pb2}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${python_out}/gen ${python_out}/handd_client
    COMMAND protobuf::protoc --python_out=${python_out}/gen -I ${PROJECT_SOURCE_DIR}/proto ${proto_file}
    COMMAND ${CMAKE_COMMAND} -E copy ${python_out}/gen/handd/v1/handd_pb2.py ${pb2}
    DEPENDS ${proto_file} protobuf::protoc
    COMMENT "protoc --python_out handd.proto"
    VERBATIM)

file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/handd_client/*.py)
set(package_copies)
foreach(src IN LISTS package_sources)
    get_filename_component(name ${src} NAME)
    set(dst ${python_out}/handd_client/${name})
    add_custom_command(OUTPUT ${dst} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${dst}
        DEPENDS ${src} VERBATIM)
    list(APPEND package_copies ${dst})
endforeach()
add_custom_target(handd_python ALL DEPENDS ${pb2} ${package_copies})
