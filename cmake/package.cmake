# `make deb`: Debian packages of what cmake/install.cmake installs, by CPack's DEB generator,
# one per install component: handd (component daemon) and handd-dev (component dev, the
# client library). Configure with -DCMAKE_INSTALL_PREFIX=/usr (the Makefile's deb target does).
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL daemon dev)
set(CPACK_PACKAGE_NAME handd)
set(CPACK_PACKAGE_VENDOR handd)
set(CPACK_PACKAGE_CONTACT "handd maintainers <handd@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "hand-manipulation daemon: data glove, 6-DoF tracker, virtual contact model")
set(CPACK_PACKAGE_DESCRIPTION
    "handd owns a data glove and a magnetic 6-DoF tracker, runs the virtual\n\
contact model of Boulic, Rezzonico and Thalmann (VRST'96) at a fixed rate\n\
and streams the corrected hand, its contacts and the virtual objects to\n\
render clients over a protobuf socket protocol. It runs as a hardened\n\
systemd service (handd.service, handd.socket); handctl and handlog control\n\
and record it. handd-dds (handd-dds.service, opt-in) publishes its streams\n\
on DDS in ROS 2's types and names.")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_STRIP_FILES TRUE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Library dependencies from what the binaries link (dpkg-shlibdeps); systemd for
# systemd-sysusers and systemd-tmpfiles, init-system-helpers for deb-systemd-helper and
# deb-systemd-invoke in the maintainer scripts.
set(CPACK_DEBIAN_DAEMON_PACKAGE_NAME handd)
set(CPACK_DEBIAN_DAEMON_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_DAEMON_PACKAGE_DEPENDS "systemd, init-system-helpers (>= 1.52)")
# handd-web serves three.js from Debian's package (docs/web.md).
set(CPACK_DEBIAN_DAEMON_PACKAGE_RECOMMENDS "libjs-three")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://example.org/handd")
# CPack puts CPACK_PACKAGE_DESCRIPTION_SUMMARY, one for both packages, before each of these.
set(CPACK_COMPONENT_DAEMON_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION}")

# handd-dev: a static library, so nothing for dpkg-shlibdeps; its header handd/v1/handd.pb.h
# is protoc's of this build's protobuf release and compiles only against that release's
# headers.
find_package(Protobuf REQUIRED)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME handd-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
string(REGEX MATCH "^([0-9]+)\\.([0-9]+)\\.([0-9]+)" _pb "${Protobuf_VERSION}")
math(EXPR _pb_next "${CMAKE_MATCH_3} + 1")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libprotobuf-dev (>= ${Protobuf_VERSION}), \
libprotobuf-dev (<< ${CMAKE_MATCH_1}.${CMAKE_MATCH_2}.${_pb_next}~), libssl-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS handd)
set(CPACK_COMPONENT_DEV_DESCRIPTION "The client library for programs of your own: C++ headers, a static\n\
library, CMake and pkg-config files, and the protocol's .proto. The C++\n\
client of the handd daemon: connect over TCP or a Unix socket,\n\
receive frames and events, ping, and control the daemon (status,\n\
parameters, scenes, calibration). find_package(handd) gives the target\n\
handd::client; pkg-config's name is handd-client.")

set(_deb ${PROJECT_BINARY_DIR}/packaging/deb)
set(HANDD_CONFIG_FILE ${CMAKE_INSTALL_FULL_SYSCONFDIR}/handd/handd.toml)
set(HANDD_DDS_CONFIG_FILE ${CMAKE_INSTALL_FULL_SYSCONFDIR}/handd/handd-dds.toml)
# The OpenXR layer's config, a conffile too when the layer is built (clients/openxr).
if(TARGET handd_openxr_layer)
    string(APPEND HANDD_CONFIG_FILE "\n${CMAKE_INSTALL_FULL_SYSCONFDIR}/handd/openxr-layer.toml")
endif()
foreach(script postinst prerm postrm conffiles)
    configure_file(${PROJECT_SOURCE_DIR}/packaging/deb/${script}.in ${_deb}/${script} @ONLY
                   FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
                   GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()
# Debian's changelog for a native package, compressed as policy asks (-n: no time stamp).
configure_file(${PROJECT_SOURCE_DIR}/packaging/deb/changelog.in ${_deb}/changelog @ONLY)
execute_process(COMMAND gzip -9nf ${_deb}/changelog)
install(FILES ${_deb}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT daemon)
install(FILES ${_deb}/changelog.gz DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/handd-dev
        COMPONENT dev)
file(CHMOD ${_deb}/conffiles PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
# The maintainer scripts and conffiles are the daemon's alone.
set(CPACK_DEBIAN_DAEMON_PACKAGE_CONTROL_EXTRA
    ${_deb}/postinst ${_deb}/prerm ${_deb}/postrm ${_deb}/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
include(CPack)
