# Socket tests against the real handd and handlog binaries (built only once both exist).
if(TARGET handd AND TARGET handlog AND TARGET handd_client)
    add_executable(test_integration_socket test_socket.cpp daemon_process.cpp)
    target_link_libraries(test_integration_socket PRIVATE handd_client GTest::gtest_main)
    target_compile_definitions(test_integration_socket PRIVATE
        HANDD_BIN="$<TARGET_FILE:handd>" HANDLOG_BIN="$<TARGET_FILE:handlog>")
    add_dependencies(test_integration_socket handd handlog)
    gtest_discover_tests(test_integration_socket DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)
endif()

# The handd binary's command line and replay determinism (runtime's tests): one executable
# per test_daemon_cli*.cpp / test_replay*.cpp.
if(TARGET handd)
    file(GLOB runtime_integration_tests CONFIGURE_DEPENDS
        ${CMAKE_CURRENT_SOURCE_DIR}/test_daemon_cli*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test_replay*.cpp)
    foreach(src IN LISTS runtime_integration_tests)
        get_filename_component(name ${src} NAME_WE)
        add_executable(${name} ${src})
        target_link_libraries(${name} PRIVATE handd_proto GTest::gtest_main)
        target_compile_definitions(${name} PRIVATE HANDD_BINARY="$<TARGET_FILE:handd>")
        add_dependencies(${name} handd)
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)
    endforeach()
endif()
