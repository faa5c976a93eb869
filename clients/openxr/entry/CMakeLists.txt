# libXrApiLayer_handd_hand_tracking.so, whose one exported symbol is the loader's negotiation,
# and its manifests: in the build tree (absolute library path, for the tests) and installed.
add_library(handd_openxr_layer MODULE entry.cpp)
handd_expose(handd_openxr_layer ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handd_openxr_layer PRIVATE handd_openxr)
set_target_properties(handd_openxr_layer PROPERTIES OUTPUT_NAME XrApiLayer_handd_hand_tracking
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# The archives' symbols (handd's, protobuf's generated code) stay inside the library, so an
# application's own protobuf or handd client cannot be bound to them.
target_link_options(handd_openxr_layer PRIVATE -Wl,--exclude-libs,ALL)
# Every symbol resolved at link time, but under a sanitizer, whose runtime the executable that
# loads the library brings.
if(NOT HANDD_SANITIZE AND NOT HANDD_TSAN)
    target_link_options(handd_openxr_layer PRIVATE -Wl,--no-undefined)
endif()

set(HANDD_OPENXR_LAYER_LIBDIR ${CMAKE_INSTALL_LIBDIR}/openxr/1/api_layers CACHE STRING
    "where the OpenXR layer's library is installed (relative to the prefix)")
set(HANDD_OPENXR_MANIFEST_DIR ${CMAKE_INSTALL_DATADIR}/openxr/1/api_layers CACHE STRING
    "where the OpenXR layer's manifests are installed (explicit.d, implicit.d; relative)")

# Build tree: one folder with the explicit manifest (XR_API_LAYER_PATH), another with the
# implicit one, each naming the built library by its absolute path.
set(_build_manifests ${PROJECT_BINARY_DIR}/openxr)

foreach(kind explicit implicit)
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/XrApiLayer_handd_hand_tracking.${kind}.json.in _json)
    string(REPLACE "@LIBRARY_PATH@" "$<TARGET_FILE:handd_openxr_layer>" _build "${_json}")
    file(GENERATE OUTPUT ${_build_manifests}/${kind}.d/XrApiLayer_handd_hand_tracking.json
         CONTENT "${_build}")
    # Installed: relative to the manifest (the loader reads it so), right under any prefix.
    file(RELATIVE_PATH _relative /prefix/${HANDD_OPENXR_MANIFEST_DIR}/${kind}.d
         /prefix/${HANDD_OPENXR_LAYER_LIBDIR}/libXrApiLayer_handd_hand_tracking.so)
    string(REPLACE "@LIBRARY_PATH@" "${_relative}" _installed "${_json}")
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/installed/${kind}.d/XrApiLayer_handd_hand_tracking.json
         "${_installed}")
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/installed/${kind}.d/XrApiLayer_handd_hand_tracking.json
            DESTINATION ${HANDD_OPENXR_MANIFEST_DIR}/${kind}.d COMPONENT daemon)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                 ${CMAKE_CURRENT_SOURCE_DIR}/XrApiLayer_handd_hand_tracking.${kind}.json.in)
endforeach()
install(TARGETS handd_openxr_layer LIBRARY DESTINATION ${HANDD_OPENXR_LAYER_LIBDIR}
        COMPONENT daemon)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/openxr-layer.toml
        DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/handd COMPONENT daemon)
