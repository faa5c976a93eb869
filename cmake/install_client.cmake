# The client library for other projects (install component `dev`, the handd-dev package):
# libhandd-client.a, the public headers include/handd/ and the generated handd/v1/handd.pb.h,
# the CMake package (find_package(handd), target handd::client) and handd-client.pc.
#
# Static: the library is small, its one dependency (protobuf) has to match the generated
# header's release anyway, and an archive has no ABI to keep (Options and the Status messages
# are in the header): a user's binary carries the client it was built with. One archive of the
# objects of handd_client, handd_wire and handd_proto, so that users link one library and
# the internal modules stay internal (their headers are not installed).
include(CMakePackageConfigHelpers)
find_package(Protobuf REQUIRED) # its version, for the package's dependency

add_library(handd_client_archive STATIC $<TARGET_OBJECTS:handd_client> $<TARGET_OBJECTS:handd_wire>
                                        $<TARGET_OBJECTS:handd_proto>)
set_target_properties(handd_client_archive PROPERTIES OUTPUT_NAME handd-client EXPORT_NAME client
                                                      LINKER_LANGUAGE CXX)
target_include_directories(handd_client_archive
    INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(handd_client_archive INTERFACE protobuf::libprotobuf OpenSSL::SSL
                                                      OpenSSL::Crypto)
target_compile_features(handd_client_archive INTERFACE cxx_std_17)

install(TARGETS handd_client_archive EXPORT handd-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY include/handd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
        FILES_MATCHING PATTERN "*.hpp")
get_target_property(_proto_gen handd_proto INTERFACE_INCLUDE_DIRECTORIES)
install(FILES ${_proto_gen}/handd/v1/handd.pb.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handd/v1
        COMPONENT dev)
# The contract itself, for clients in other languages.
install(FILES proto/handd/v1/handd.proto DESTINATION ${CMAKE_INSTALL_DATADIR}/handd/proto/handd/v1
        COMPONENT dev)

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/handd)
set(HANDD_PROTOBUF_VERSION ${Protobuf_VERSION})
install(EXPORT handd-targets NAMESPACE handd:: FILE handd-targets.cmake
        DESTINATION ${_cmake_dir} COMPONENT dev)
configure_package_config_file(packaging/dev/handd-config.cmake.in
    ${PROJECT_BINARY_DIR}/packaging/dev/handd-config.cmake INSTALL_DESTINATION ${_cmake_dir})
# 0.x: a new minor may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/packaging/dev/handd-config-version.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/packaging/dev/handd-config.cmake
              ${PROJECT_BINARY_DIR}/packaging/dev/handd-config-version.cmake
        DESTINATION ${_cmake_dir} COMPONENT dev)

# The .pc names its prefix from where it lies, so one file serves /usr, a DESTDIR and any
# `cmake --install --prefix`: as many ".." as the libdir's pkgconfig folder is deep.
string(REGEX REPLACE "[^/]+" ".." HANDD_PC_UP "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
configure_file(packaging/dev/handd-client.pc.in ${PROJECT_BINARY_DIR}/packaging/dev/handd-client.pc
               @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/packaging/dev/handd-client.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
