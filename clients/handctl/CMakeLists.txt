# handctl: status, scene load, parameters and contact reset of a running handd.
find_package(CLI11 REQUIRED)
file(GLOB handctl_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(handctl ${handctl_sources})
handd_expose(handctl ${CMAKE_CURRENT_SOURCE_DIR})
# The scene files and the parameter table are the daemon's own (config/); os/ names file types
# the way the daemon words a refused file.
target_link_libraries(handctl PRIVATE handd_client handd_wire handd_config handd_os handd_client_flags CLI11::CLI11)
handd_cli_source(main.cpp)
