# `cmake --install`: the binaries, the systemd units, sysusers and tmpfiles entries, the udev
# rules, the example config and the service docs (component `daemon`, the handd package);
# the client library for other projects (component `dev`, the handd-dev package,
# cmake/install_client.cmake). `cmake --install --component dev` installs the library alone,
# also under a prefix the daemon's absolute unit folders would not fit.
include(GNUInstallDirs)
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME daemon)

# Where systemd looks, from systemd.pc when it is there (Debian: /lib/systemd/system,
# /usr/lib/sysusers.d, /usr/lib/tmpfiles.d); each can be set on the command line.
find_package(PkgConfig QUIET)
set(_unit_dir /lib/systemd/system)
set(_sysusers_dir /usr/lib/sysusers.d)
set(_tmpfiles_dir /usr/lib/tmpfiles.d)
set(_udev_dir /lib/udev)
if(PKG_CONFIG_FOUND)
    pkg_get_variable(_pc_unit_dir systemd systemdsystemunitdir)
    pkg_get_variable(_pc_sysusers_dir systemd sysusersdir)
    pkg_get_variable(_pc_tmpfiles_dir systemd tmpfilesdir)
    pkg_get_variable(_pc_udev_dir udev udevdir)
    foreach(v unit_dir sysusers_dir tmpfiles_dir udev_dir)
        if(_pc_${v})
            set(_${v} ${_pc_${v}})
        endif()
    endforeach()
endif()
set(HANDD_SYSTEMD_UNIT_DIR ${_unit_dir} CACHE PATH "systemd system unit folder")
set(HANDD_SYSUSERS_DIR ${_sysusers_dir} CACHE PATH "sysusers.d folder")
set(HANDD_TMPFILES_DIR ${_tmpfiles_dir} CACHE PATH "tmpfiles.d folder")
set(HANDD_UDEV_RULES_DIR ${_udev_dir}/rules.d CACHE PATH "udev rules folder")

# The user-facing executables (handview only when its OpenGL dependencies were found).
foreach(tool handd handlog handctl handd-fake handview handd-dds handd-web)
    if(TARGET ${tool})
        install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    endif()
endforeach()

# The units name the binary, the config and the docs by their /usr paths, so that the
# source file itself passes systemd-analyze; another prefix is written into the copies.
set(_config ${CMAKE_INSTALL_FULL_SYSCONFDIR}/handd/handd.toml)
foreach(unit handd.service handd.socket handd-web.service)
    file(READ ${PROJECT_SOURCE_DIR}/systemd/${unit} _text)
    string(REPLACE "/usr/bin/handd" "${CMAKE_INSTALL_FULL_BINDIR}/handd" _text "${_text}")
    string(REPLACE "/etc/handd/handd.toml" "${_config}" _text "${_text}")
    string(REPLACE "/usr/share/doc/handd" "${CMAKE_INSTALL_FULL_DOCDIR}" _text "${_text}")
    file(WRITE ${PROJECT_BINARY_DIR}/systemd/${unit} "${_text}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                 ${PROJECT_SOURCE_DIR}/systemd/${unit})
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/systemd/handd.service ${PROJECT_BINARY_DIR}/systemd/handd.socket
        ${PROJECT_BINARY_DIR}/systemd/handd-web.service DESTINATION ${HANDD_SYSTEMD_UNIT_DIR})
install(FILES systemd/handd.sysusers DESTINATION ${HANDD_SYSUSERS_DIR} RENAME handd.conf)
install(FILES systemd/handd.tmpfiles DESTINATION ${HANDD_TMPFILES_DIR} RENAME handd.conf)
# The udev rules give the service's group (and the user at the seat) the devices it drives.
install(FILES systemd/70-handd.rules DESTINATION ${HANDD_UDEV_RULES_DIR})
install(FILES systemd/handd.toml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/handd)
install(FILES docs/service.md docs/configuration.md docs/protocol.md docs/web.md README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# handd-dds (when Cyclone DDS was found): its unit, its settings, and its message types for
# ROS 2 users: the IDL and the handd_msgs package (docs/dds.md).
if(TARGET handd-dds)
    file(READ ${PROJECT_SOURCE_DIR}/systemd/handd-dds.service _text)
    string(REPLACE "/usr/bin/handd-dds" "${CMAKE_INSTALL_FULL_BINDIR}/handd-dds" _text "${_text}")
    string(REPLACE "/etc/handd/" "${CMAKE_INSTALL_FULL_SYSCONFDIR}/handd/" _text "${_text}")
    string(REPLACE "/usr/share/doc/handd" "${CMAKE_INSTALL_FULL_DOCDIR}" _text "${_text}")
    file(WRITE ${PROJECT_BINARY_DIR}/systemd/handd-dds.service "${_text}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                 ${PROJECT_SOURCE_DIR}/systemd/handd-dds.service)
    install(FILES ${PROJECT_BINARY_DIR}/systemd/handd-dds.service
            DESTINATION ${HANDD_SYSTEMD_UNIT_DIR})
    install(FILES systemd/handd-dds.toml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/handd)
    install(DIRECTORY clients/dds/idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/handd/dds/idl)
    install(DIRECTORY clients/dds/ros/handd_msgs
            DESTINATION ${CMAKE_INSTALL_DATADIR}/handd/dds/ros)
    install(FILES clients/dds/handd.rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/handd/dds)
    install(FILES docs/dds.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()
# handd-web's page (docs/web.md); three.js comes from libjs-three, which the package recommends.
install(DIRECTORY clients/web/page/ DESTINATION ${CMAKE_INSTALL_DATADIR}/handd/web)
install(FILES docs/images/web-page.png DESTINATION ${CMAKE_INSTALL_DOCDIR}/images)

include(cmake/install_client.cmake)
