# handd_web_schemas: the C++ code of Foxglove's scene schema (foxglove/scene_update.proto), which
# handd-web's scene channel is written in. Generated code: no warnings, system includes.
find_package(Protobuf REQUIRED)
set(handd_web_schema_out ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${handd_web_schema_out})
add_library(handd_web_schemas STATIC)
protobuf_generate(TARGET handd_web_schemas LANGUAGE cpp
    PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/scene_update.proto
    IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${handd_web_schema_out})
target_compile_options(handd_web_schemas PRIVATE -w)
target_include_directories(handd_web_schemas SYSTEM PUBLIC ${handd_web_schema_out})
target_link_libraries(handd_web_schemas PUBLIC protobuf::libprotobuf)
