# Unit tests: one executable per test_*.cpp. Each names the handd libraries it needs in a
# `// links: lib...` line under its header comment (handd_model and GoogleTest always), so a
# test sees exactly the modules it says it uses, like any other target.
# Helpers shared by several unit tests (tests/unit/*.hpp).
find_package(spdlog REQUIRED) # test_log drives the spdlog bridge
add_library(handd_test_unit INTERFACE)
handd_expose(handd_test_unit ${CMAKE_CURRENT_SOURCE_DIR})

# The ThreadSanitizer build (make test-tsan) runs the tests whose threads share memory: the
# runtime's loop, scene changes, slots and frame ring, the bounded queue, the recorders, the
# server (and its encodings shared by the io threads), the log pipeline, the reload worker and
# one tracker device shared between consumers (its device thread against start and stop).
set(handd_tsan_tests test_runtime test_runtime_hands test_runtime_scene test_scene_load
    test_recorders test_runtime_slot test_bounded_queue test_frame_pool test_server test_server_latest
    test_send_batch test_log test_server_handoff test_frame_encoding test_server_fanout
    test_reload_worker test_server_deltas test_tracker_sharing test_shared_trackers_pty)

if(NOT HANDD_UNIT_TESTS)
    return() # the helpers above serve the integration tests and benchmarks too
endif()

file(GLOB_RECURSE unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src IN LISTS unit_tests)
    get_filename_component(name ${src} NAME_WE)
    if(HANDD_TSAN AND NOT name IN_LIST handd_tsan_tests)
        continue()
    endif()
    file(STRINGS ${src} links REGEX "^// links:" LIMIT_COUNT 1)
    if(NOT links)
        message(FATAL_ERROR "${src}: no '// links:' line under its header comment")
    endif()
    string(REGEX REPLACE "^// links:[ ]*" "" links "${links}")
    separate_arguments(links)
    add_executable(${name} ${src})
    handd_test_pch(${name})
    target_link_libraries(${name} PRIVATE handd_model handd_test_unit ${links} GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE HANDD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # Driver tests: those with the harness run against handd-fake.
    file(STRINGS ${src} uses_fake REGEX "driver_harness.hpp|fake_process.hpp" LIMIT_COUNT 1)
    if(uses_fake)
        target_compile_definitions(${name} PRIVATE HANDD_FAKE_BIN="$<TARGET_FILE:handd-fake>")
        add_dependencies(${name} handd-fake)
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()

# One target that builds what the ThreadSanitizer run needs.
if(HANDD_TSAN)
    add_custom_target(handd_tsan_tests DEPENDS ${handd_tsan_tests})
endif()
