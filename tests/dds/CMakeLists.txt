# handd-dds's tests: one executable; Cyclone pinned to loopback by every test (dds_loopback).
if(NOT TARGET handd-dds)
    return()
endif()
# The loopback configuration, handd-dds as a child and the subscriber: also make bench's
# (tests/bench/dds).
add_library(handd_test_dds STATIC dds_loopback.cpp dds_reader.cpp)
handd_expose(handd_test_dds ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handd_test_dds PUBLIC handd_dds_bridge handd_test_daemon)
target_compile_definitions(handd_test_dds PRIVATE HANDD_DDS_BIN="$<TARGET_FILE:handd-dds>")
add_executable(test_dds test_dds_names.cpp test_dds_stream.cpp test_dds_bridge_parts.cpp)
handd_test_pch(test_dds)
target_link_libraries(test_dds PRIVATE handd_test_dds handd_dds_bridge handd_test_daemon
    handd_client GTest::gtest_main)
add_dependencies(test_dds handd handd-dds)
target_compile_definitions(test_dds PRIVATE HANDD_DDS_BIN="$<TARGET_FILE:handd-dds>"
    HANDD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_dds DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)
