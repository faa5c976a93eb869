# handd_server: Asio acceptors, sessions, framing, fan-out, control authorisation.
find_package(spdlog REQUIRED)
handd_module(handd_server ${CMAKE_CURRENT_SOURCE_DIR} handd_proto spdlog::spdlog Threads::Threads)
target_compile_definitions(handd_server PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
