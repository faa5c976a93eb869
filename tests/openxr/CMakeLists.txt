# The OpenXR layer's tests: the test runtime (a shared library and its manifest, selected with
# XR_RUNTIME_JSON), and one executable: the layer's parts alone, and the layer through the real
# loader with Khronos's core validation layer above it, against the test runtime and handd.
find_package(OpenXR QUIET)
if(NOT TARGET handd_openxr_layer OR NOT OpenXR_FOUND)
    return()
endif()
set(_core_validation_dir /usr/share/openxr/1/api_layers/explicit.d)
if(NOT EXISTS ${_core_validation_dir}/XrApiLayer_core_validation.x86_64-linux-gnu.json)
    message(STATUS "openxr-layer-corevalidation not installed: no OpenXR layer tests")
    return()
endif()

add_library(handd_test_openxr_runtime MODULE runtime/test_runtime.cpp)
handd_expose(handd_test_openxr_runtime ${CMAKE_CURRENT_SOURCE_DIR})
# Only its headers of the layer (the negotiation structures): it links nothing of it.
target_include_directories(handd_test_openxr_runtime PRIVATE
    ${PROJECT_BINARY_DIR}/include/handd_openxr)
target_link_libraries(handd_test_openxr_runtime PRIVATE OpenXR::headers glm::glm)
set_target_properties(handd_test_openxr_runtime PROPERTIES CXX_VISIBILITY_PRESET hidden)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/runtime/runtime.json.in _json)
string(REPLACE "@LIBRARY_PATH@" "$<TARGET_FILE:handd_test_openxr_runtime>" _json "${_json}")
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_runtime.json CONTENT "${_json}")

# The application, in a process of its own: the layer it loads carries protobuf's generated
# handd.proto, which the test's client library registers too.
add_executable(handd_test_xr_app app/main.cpp app/xr_app.cpp)
handd_expose(handd_test_xr_app ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handd_test_xr_app PRIVATE OpenXR::openxr_loader glm::glm)
add_dependencies(handd_test_xr_app handd_openxr_layer handd_test_openxr_runtime)

file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_openxr_layer ${_sources})
handd_expose(test_openxr_layer ${CMAKE_CURRENT_SOURCE_DIR})
handd_test_pch(test_openxr_layer)
target_link_libraries(test_openxr_layer PRIVATE handd_openxr handd_test_daemon handd_client
    OpenXR::headers GTest::gtest_main)
add_dependencies(test_openxr_layer handd handd-fake handd_test_xr_app)
target_compile_definitions(test_openxr_layer PRIVATE
    HANDD_TEST_RUNTIME_JSON="${CMAKE_CURRENT_BINARY_DIR}/test_runtime.json"
    HANDD_LAYER_MANIFEST_DIR="${PROJECT_BINARY_DIR}/openxr/explicit.d"
    HANDD_CORE_VALIDATION_DIR="${_core_validation_dir}"
    HANDD_TEST_XR_APP="$<TARGET_FILE:handd_test_xr_app>"
    HANDD_TEST_LSAN_SUPPRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
gtest_discover_tests(test_openxr_layer DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120
                     LABELS integration)

# The installed layer: its files, its manifests' library path, an application on it.
add_test(NAME OpenXrLayer.InstallsAndLoads
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DDEST=${CMAKE_CURRENT_BINARY_DIR}/install-check
                 -DTEST=$<TARGET_FILE:test_openxr_layer>
                 -DLIBDIR=${HANDD_OPENXR_LAYER_LIBDIR}
                 -DMANIFESTDIR=${HANDD_OPENXR_MANIFEST_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
set_tests_properties(OpenXrLayer.InstallsAndLoads PROPERTIES LABELS integration TIMEOUT 120)

# scripts/openxr-calibrate finds a known world_from_stage from noisy pairs.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME OpenXrLayer.CalibrateFindsWorldFromStage
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_calibrate.py)
set_tests_properties(OpenXrLayer.CalibrateFindsWorldFromStage PROPERTIES LABELS integration)
