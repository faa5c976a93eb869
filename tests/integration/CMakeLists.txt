# Integration tests: the real handd and handlog binaries over real sockets.
add_library(handd_test_daemon STATIC daemon_process.cpp frame_analysis.cpp raw_peer.cpp
                                     fake_process.cpp)
handd_expose(handd_test_daemon ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handd_test_daemon PUBLIC handd_client handd_client_seam handd_wire
                                              handd_test_unit)
target_compile_definitions(handd_test_daemon PUBLIC
    HANDD_BIN="$<TARGET_FILE:handd>"
    HANDLOG_BIN="$<TARGET_FILE:handlog>" HANDCTL_BIN="$<TARGET_FILE:handctl>"
    HANDD_FAKE_BIN="$<TARGET_FILE:handd-fake>")

# One executable per test_*.cpp; each runs against the binaries it names, built first.
file(GLOB integration_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src IN LISTS integration_tests)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    handd_test_pch(${name})
    target_link_libraries(${name} PRIVATE handd_test_daemon handd_client GTest::gtest_main)
    add_dependencies(${name} handd handlog handctl handd-fake)
    target_compile_definitions(${name} PRIVATE HANDD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # The device tests compute the angles and poses they expect with the model's own code.
    if(name MATCHES "^test_device")
        target_link_libraries(${name} PRIVATE handd_model handd_config)
    endif()
    # The replay of recordings made before two hands reads them from tests/data.
    if(name STREQUAL "test_replay_compat")
        target_compile_definitions(${name} PRIVATE
            HANDD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
    endif()
    # The object deltas' test writes a scenario's scene, read with the unit tests' raw peer.
    if(name STREQUAL "test_object_deltas")
        target_link_libraries(${name} PRIVATE handd_sim handd_model handd_test_unit)
    endif()
    # The paper's behaviours through handd in real time (label fidelity): their figures are
    # those of a daemon that keeps its 1 kHz, which the release build does and a sanitizer
    # build, at several times the CPU per tick beside other tests, may not. make test runs
    # them in the release build; the same scenarios run in-process under ASan
    # (test_paper_scenarios, test_left_hand, test_rate_independence).
    # One label each: gtest_discover_tests passes a list's items as separate properties.
    set(properties TIMEOUT 120 LABELS integration)
    if(name STREQUAL "test_paper_e2e" OR name STREQUAL "test_two_hands_e2e")
        set(properties TIMEOUT 120 LABELS fidelity)
    endif()
    # CTest starts the costliest tests first, which in a fresh build tree (no timings of an
    # earlier run, Testing/Temporary/CTestCostData.txt) are those with a COST: the two-hand
    # scenarios (10 to 23 s each; the one-hand ones 1 to 8 s), lest the longest end the
    # fidelity run alone (58 s at two at once in the files' order, 48 s this way).
    if(name STREQUAL "test_two_hands_e2e")
        list(APPEND properties COST 20)
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endforeach()
