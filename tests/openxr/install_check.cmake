# cmake -DBUILD_DIR=... -DDEST=... -DTEST=... -DLIBDIR=... -DMANIFESTDIR=... -P install_check.cmake:
# `cmake --install` of the daemon component into DEST; the layer's installed manifests name the
# installed library (by a path relative to them), and the application test runs on the
# installed explicit manifest.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${DEST})
execute_process(COMMAND ${CMAKE_COMMAND} -E env DESTDIR=${DEST}
                        ${CMAKE_COMMAND} --install ${BUILD_DIR} --component daemon --prefix /usr
                RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
    message(FATAL_ERROR "cmake --install failed: ${status}")
endif()
set(library ${DEST}/usr/${LIBDIR}/libXrApiLayer_handd_hand_tracking.so)
if(NOT EXISTS ${library})
    message(FATAL_ERROR "not installed: ${library}")
endif()
foreach(kind explicit implicit)
    set(manifest ${DEST}/usr/${MANIFESTDIR}/${kind}.d/XrApiLayer_handd_hand_tracking.json)
    file(READ ${manifest} json)
    string(JSON path GET "${json}" api_layer library_path)
    get_filename_component(resolved ${DEST}/usr/${MANIFESTDIR}/${kind}.d/${path} REALPATH)
    get_filename_component(expected ${library} REALPATH)
    if(NOT resolved STREQUAL expected)
        message(FATAL_ERROR "${manifest}: library_path ${path} is ${resolved}, not ${expected}")
    endif()
endforeach()
string(JSON enable GET "${json}" api_layer enable_environment)
if(NOT enable STREQUAL "HANDD_OPENXR_LAYER")
    message(FATAL_ERROR "the implicit manifest's enable_environment is '${enable}'")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env
                        HANDD_TEST_LAYER_MANIFEST_DIR=${DEST}/usr/${MANIFESTDIR}/explicit.d
                        ${TEST} --gtest_filter=OpenXrLayer.StaysOutOfTheWayWithoutHandd
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT status EQUAL 0)
    message(FATAL_ERROR "the installed layer: ${out}")
endif()
file(REMOVE_RECURSE ${DEST})
