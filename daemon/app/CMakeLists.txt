# handd_app: the daemon's composition, the one place that knows both runtime and server: flags
# and config file, the driver table, the adapter from runtime to server, the status line;
# systemd (notify, watchdog, socket activation), signals and reload.
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
handd_module(handd_app ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_model handd_config handd_server handd_log
    PRIVATE handd_runtime handd_messages handd_tls handd_sim handd_recording_input handd_wire
            handd_drivers_common handd_drivers_cyberglove handd_drivers_fivedt
            handd_drivers_flock handd_drivers_fastrak handd_drivers_polhemus_usb
            handd_drivers_trakstar CLI11::CLI11 PkgConfig::LIBSYSTEMD)
target_compile_definitions(handd_app PRIVATE HANDD_VERSION="${PROJECT_VERSION}")
handd_cli_source(options.cpp)
