# Fuzz targets of every file reader (scene, hand, calibration, config, recording) and of the
# server's reading of client bytes. Like the decoder targets of tests/fuzz/CMakeLists.txt:
# with HANDD_FUZZ (clang) libFuzzer binaries (`make fuzz`); otherwise plain executables that
# replay their corpus (tests/fuzz/corpus/TARGET) under CTest, in every build.
set(handd_input_fuzz_targets
    fuzz_scene_file:handd_config
    fuzz_hand_file:handd_config
    fuzz_calibration_file:handd_config
    fuzz_config:handd_app
    fuzz_recording:handd_runtime
    fuzz_protocol:handd_server
    fuzz_tls:handd_server
    fuzz_web:handd_web_core)
if(HANDD_FUZZ)
    # Coverage in the libraries the targets reach, for libFuzzer's guidance.
    foreach(lib handd_config handd_messages handd_model handd_app handd_runtime handd_server
                handd_wire handd_recording_input handd_web_core handd_tls)
        target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
    endforeach()
    # clang (only this build uses it) sees an unused constant in model/hand.cpp that
    # GCC does not; the model is not this build's to change.
    target_compile_options(handd_model PRIVATE -Wno-error=unused-const-variable)
endif()
foreach(entry IN LISTS handd_input_fuzz_targets)
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 name)
    list(GET parts 1 lib)
    if(HANDD_FUZZ)
        add_executable(${name} ${CMAKE_CURRENT_LIST_DIR}/${name}.cpp)
        target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
        target_link_options(${name} PRIVATE -fsanitize=fuzzer)
        add_test(NAME Fuzz.${name}
                 COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzz.sh ${PROJECT_BINARY_DIR}
                         ${HANDD_FUZZ_SECONDS} ${name})
        set_tests_properties(Fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
    else()
        add_executable(${name} ${CMAKE_CURRENT_LIST_DIR}/${name}.cpp
                               ${CMAKE_CURRENT_LIST_DIR}/fuzz_files_main.cpp)
        add_test(NAME ${name}_replay
                 COMMAND ${name} ${CMAKE_CURRENT_LIST_DIR}/corpus/${name})
        set_tests_properties(${name}_replay PROPERTIES LABELS fuzz TIMEOUT 120)
    endif()
    handd_expose(${name} ${CMAKE_CURRENT_LIST_DIR})
    target_link_libraries(${name} PRIVATE ${lib} handd_messages handd_recording_input handd_wire
                                          handd_config)
endforeach()
# fuzz_web serves from the page's folder (its own files as the only ones there are); its TLS
# entry is the gateway's (handd_tls's policy, Beast's detection of a ClientHello).
find_package(Boost 1.74 REQUIRED)
target_compile_definitions(fuzz_web PRIVATE
    HANDD_WEB_PAGE_DIR="${PROJECT_SOURCE_DIR}/clients/web/page")
target_link_libraries(fuzz_web PRIVATE handd_tls Boost::headers OpenSSL::SSL OpenSSL::Crypto)
