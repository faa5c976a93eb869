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
# CTest starts a fresh build tree's tests in the order they were added, which in the TSan build
# is this list's: the server's, 4 to 15 s each under TSan, first, so that none of them is left
# to run alone at the end (34 s for the run in the files' order, 28 s in this one).
set(handd_tsan_tests test_server_deltas test_server_latest test_server_fanout test_server
    test_server_handoff test_runtime test_runtime_hands test_runtime_scene test_scene_load
    test_recorders test_runtime_slot test_bounded_queue test_frame_pool test_send_batch test_log
    test_frame_encoding test_reload_worker test_tracker_sharing test_shared_trackers_pty
    test_welcome_queue test_server_welcomes)

if(NOT HANDD_UNIT_TESTS)
    return() # the helpers above serve the integration tests and benchmarks too
endif()

# How CTest sees a unit test executable: "case", one CTest test per GoogleTest test (found by
# running the executable after its link), so that `ctest -R Suite.Name` picks one; or
# "executable", one CTest test per executable, all its tests in one process (make test's
# sanitizer builds: each process start of a sanitizer build costs some 0.1 s of CPU, leak check
# included, which over 700 unit tests was a tenth of the ASan run). A file whose tests take long
# says `// shards: N` under its header comment to run as N CTest tests (GoogleTest's sharding),
# side by side.
set(HANDD_UNIT_CTEST "case" CACHE STRING "case: a CTest test per GoogleTest test; executable: per executable")
set_property(CACHE HANDD_UNIT_CTEST PROPERTY STRINGS case executable)
function(handd_unit_ctest_executable name src)
    file(STRINGS ${src} shards REGEX "^// shards:" LIMIT_COUNT 1)
    string(REGEX REPLACE "^// shards:[ ]*" "" shards "${shards}")
    if(NOT shards)
        add_test(NAME ${name} COMMAND ${name})
        set_tests_properties(${name} PROPERTIES LABELS unit)
        return()
    endif()
    math(EXPR last "${shards} - 1")
    foreach(i RANGE ${last})
        math(EXPR shown "${i} + 1")
        add_test(NAME ${name}.${shown}of${shards} COMMAND ${name})
        set_tests_properties(${name}.${shown}of${shards} PROPERTIES LABELS unit
            ENVIRONMENT "GTEST_TOTAL_SHARDS=${shards};GTEST_SHARD_INDEX=${i}")
    endforeach()
endfunction()

file(GLOB_RECURSE unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(HANDD_TSAN) # the listed tests only, in the list's order
    set(listed "")
    foreach(name IN LISTS handd_tsan_tests)
        foreach(src IN LISTS unit_tests)
            get_filename_component(file_name ${src} NAME_WE)
            if(file_name STREQUAL name)
                list(APPEND listed ${src})
            endif()
        endforeach()
        if(NOT listed MATCHES "/${name}\\.cpp(;|$)")
            message(FATAL_ERROR "handd_tsan_tests: no tests/unit/**/${name}.cpp")
        endif()
    endforeach()
    set(unit_tests ${listed})
endif()
foreach(src IN LISTS unit_tests)
    get_filename_component(name ${src} NAME_WE)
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
    if(HANDD_UNIT_CTEST STREQUAL "executable")
        handd_unit_ctest_executable(${name} ${src})
    else()
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
    endif()
endforeach()

# One target that builds what the ThreadSanitizer run needs.
if(HANDD_TSAN)
    add_custom_target(handd_tsan_tests DEPENDS ${handd_tsan_tests})
endif()
