# The OpenXR API layer XR_APILAYER_handd_hand_tracking (docs/openxr.md): handd_openxr is the
# layer's code (a static, position-independent archive the tests link too), entry/ the shared
# library the loader opens, with its manifests. Built when libopenxr-dev is there.
find_package(OpenXR QUIET)
if(NOT OpenXR_FOUND)
    message(STATUS "OpenXR headers not found: no XR_APILAYER_handd_hand_tracking")
    return()
endif()
find_package(tomlplusplus REQUIRED)
include(GNUInstallDirs)
handd_module(handd_openxr ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_client handd_proto OpenXR::headers glm::glm Threads::Threads
    PRIVATE tomlplusplus::tomlplusplus)
# Inside an application's process: nothing of it is seen from outside the layer library.
set_target_properties(handd_openxr PROPERTIES POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_subdirectory(entry)
