# handd-web's tests: its HTTP side, the Foxglove protocol from a C++ client (decoded with the
# advertised schema, compared with the client library's frames), hostile input, Foxglove's own
# Node client, the page in headless Chromium, TLS and the viewer token. One executable; Beast in
# ws_client.cpp alone.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(test_web test_web_http.cpp test_web_stream.cpp test_web_hostile.cpp
    test_web_node.cpp test_web_page.cpp test_web_slow_link.cpp test_web_tls.cpp
    test_web_access.cpp test_web_limits.cpp test_web_outbox.cpp
    test_web_link.cpp test_web_flood.cpp
    gateway_process.cpp ws_client.cpp)
handd_test_pch(test_web)
handd_expose(test_web ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_web PRIVATE handd_test_daemon handd_client handd_view_image
    handd_web_core nlohmann_json::nlohmann_json Boost::headers OpenSSL::SSL OpenSSL::Crypto
    GTest::gtest_main)
add_dependencies(test_web handd handd-web)
set(handd_web_node_dir ${CMAKE_CURRENT_BINARY_DIR}/node)
target_compile_definitions(test_web PRIVATE
    HANDD_WEB_BIN="$<TARGET_FILE:handd-web>" HANDD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HANDD_THREE_DIR="${HANDD_THREE_DIR}" HANDD_WEB_NODE_DIR="${handd_web_node_dir}"
    HANDD_WEB_NODE_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/node"
    HANDD_WEB_SCREENSHOT="${CMAKE_CURRENT_BINARY_DIR}/web-page.png")
# The page in Chromium takes the longest (a browser on SwiftShader); what it drives in the
# gateway (acked frames, every channel's decoding) the other tests drive too, so the sanitizer
# build, which runs them all under ASan, leaves it to the release build.
if(HANDD_SANITIZE)
    target_compile_definitions(test_web PRIVATE HANDD_WEB_NO_BROWSER=1)
endif()
gtest_discover_tests(test_web DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)
