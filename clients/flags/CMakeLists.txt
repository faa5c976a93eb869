# The connection flags the command-line clients share (header only, CLI11).
find_package(CLI11 REQUIRED)
handd_module(handd_client_flags ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC CLI11::CLI11)
