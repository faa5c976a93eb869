# handd_server: Asio acceptors, sessions, framing, fan-out, control authorisation.
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBURING REQUIRED IMPORTED_TARGET liburing)
handd_module(handd_server ${CMAKE_CURRENT_SOURCE_DIR} handd_proto spdlog::spdlog Threads::Threads
             PkgConfig::LIBURING)
# The clock of samples and frames (header only).
target_include_directories(handd_server PUBLIC ${PROJECT_SOURCE_DIR}/drivers/include)
target_compile_definitions(handd_server PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
