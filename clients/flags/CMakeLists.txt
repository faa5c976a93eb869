# The flags the command-line clients share (header only, CLI11): connection flags, --version,
# usage errors, range checks and the endpoint check (wire/'s parser, as the client uses it).
find_package(CLI11 REQUIRED)
handd_module(handd_client_flags ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC CLI11::CLI11 handd_wire)
# --version prints the daemon's version: the project's, as daemon/app defines HANDD_VERSION.
target_compile_definitions(handd_client_flags INTERFACE HANDD_CLIENT_VERSION="${PROJECT_VERSION}")
