# handd_server: Asio acceptors, sessions, fan-out, control authorisation. Knows nothing of the
# runtime: the daemon reaches it through DaemonHooks.
find_package(PkgConfig REQUIRED)
# liburing is optional: found, the frame writes of a tick go out in one io_uring submission;
# missing (or HANDD_LIBURING=OFF), one sendmsg per client.
option(HANDD_LIBURING "Use liburing for batched frame writes when it is found" ON)
if(HANDD_LIBURING)
    pkg_check_modules(LIBURING IMPORTED_TARGET liburing)
endif()
handd_module(handd_server ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_wire handd_os handd_asio handd_pacing PRIVATE handd_log handd_tls Threads::Threads OpenSSL::SSL OpenSSL::Crypto)
if(LIBURING_FOUND)
    message(STATUS "handd: liburing ${LIBURING_VERSION} found: frame writes can use io_uring")
    target_link_libraries(handd_server PRIVATE PkgConfig::LIBURING)
    target_compile_definitions(handd_server PUBLIC HANDD_HAVE_LIBURING=1)
else()
    message(STATUS "handd: liburing not found: frame writes use one sendmsg per client")
endif()
# The kernel's tcp_info (with tcpi_min_rtt, which glibc's lacks) clashes with glibc's
# <netinet/tcp.h> in one translation unit: this file is compiled on its own.
set_source_files_properties(link_delay.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
