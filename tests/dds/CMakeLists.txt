# handd-dds's tests: one executable; Cyclone pinned to loopback by every test (dds_loopback).
if(NOT TARGET handd-dds)
    return()
endif()
add_executable(test_dds test_dds_names.cpp test_dds_stream.cpp dds_loopback.cpp dds_reader.cpp)
handd_expose(test_dds ${CMAKE_CURRENT_SOURCE_DIR})
handd_test_pch(test_dds)
target_link_libraries(test_dds PRIVATE handd_dds_bridge handd_test_daemon handd_client
    GTest::gtest_main)
add_dependencies(test_dds handd handd-dds)
target_compile_definitions(test_dds PRIVATE HANDD_DDS_BIN="$<TARGET_FILE:handd-dds>"
    HANDD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_dds DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)
