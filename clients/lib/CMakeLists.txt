# handd_client: connect, handshake, frame stream, control, ping. Users include its installed
# header set, include/handd/ (cmake/install_client.cmake installs it); this folder is its own.
# On handd_wire (and header-only Asio) alone, and OpenSSL for tls:// endpoints: a thin client
# pulls in nothing of the daemon.
# Position-independent, as the archive installed from it may go into a user's shared library.
handd_module(handd_client ${CMAKE_CURRENT_SOURCE_DIR} INCLUDE ${PROJECT_SOURCE_DIR}/include
    PUBLIC handd_proto PRIVATE handd_wire handd_asio OpenSSL::SSL OpenSSL::Crypto)
set_target_properties(handd_client PROPERTIES POSITION_INDEPENDENT_CODE ON)
