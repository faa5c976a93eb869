# daemon: every subfolder with a CMakeLists.txt.
handd_subdirs()

# The handd executable: flags + config -> devices (the driver table lives here) + runtime + server.
add_executable(handd main.cpp driver_table.cpp)
target_link_libraries(handd PRIVATE handd_runtime handd_server handd_protocol handd_scenarios
    handd_drivers_sim handd_drivers_replay)
target_compile_definitions(handd PRIVATE HANDD_VERSION="${PROJECT_VERSION}")
