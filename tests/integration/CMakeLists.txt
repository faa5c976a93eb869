# Socket tests against the real handd and handlog binaries (built only once both exist).
if(TARGET handd AND TARGET handlog AND TARGET handd_client)
    add_executable(test_integration_socket test_socket.cpp daemon_process.cpp)
    target_link_libraries(test_integration_socket PRIVATE handd_client GTest::gtest_main)
    target_compile_definitions(test_integration_socket PRIVATE
        HANDD_BIN="$<TARGET_FILE:handd>" HANDLOG_BIN="$<TARGET_FILE:handlog>")
    add_dependencies(test_integration_socket handd handlog)
    gtest_discover_tests(test_integration_socket DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)
endif()
