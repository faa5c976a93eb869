# handctl: status, scene load, parameters and contact reset of a running handd.
find_package(CLI11 REQUIRED)
file(GLOB handctl_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(handctl ${handctl_sources})
target_link_libraries(handctl PRIVATE handd_client handd_protocol CLI11::CLI11)
# The scene TOML parser is the daemon's own (daemon/runtime/scene_file.hpp).
target_link_libraries(handctl PRIVATE handd_runtime)
