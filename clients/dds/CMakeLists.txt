# handd-dds: handd's streams on DDS through Cyclone DDS, in ROS 2's types (docs/dds.md).
find_package(CycloneDDS REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
enable_language(C)

# The C types of idl/ (ROS 2's messages as rosidl_generator_dds_idl writes them, and
# handd_msgs), generated once into one static library: the generator's own target would
# compile them again in every target that links it.
file(GLOB_RECURSE handd_dds_idl_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl)
idlc_generate(TARGET handd_dds_idl FILES ${handd_dds_idl_files}
              BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl DEFAULT_EXTENSIBILITY final)
get_target_property(handd_dds_generated handd_dds_idl INTERFACE_SOURCES)
list(FILTER handd_dds_generated INCLUDE REGEX "\\.c$")
add_library(handd_dds_types STATIC ${handd_dds_generated})
add_dependencies(handd_dds_types handd_dds_idl_generate)
# Generated code: not ours to keep warning-free.
set_source_files_properties(${handd_dds_generated} PROPERTIES COMPILE_OPTIONS "-w")
target_include_directories(handd_dds_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(handd_dds_types PUBLIC CycloneDDS::ddsc)

handd_module(handd_dds_bridge ${CMAKE_CURRENT_SOURCE_DIR}/bridge
    PUBLIC handd_dds_types handd_proto
    PRIVATE handd_client tomlplusplus::tomlplusplus)

add_executable(handd-dds main.cpp)
handd_expose(handd-dds ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handd-dds PRIVATE handd_dds_bridge handd_client_flags CLI11::CLI11)
handd_cli_source(main.cpp)
