# The test suite (GoogleTest via CTest) and the benchmarks.
find_package(GTest REQUIRED)
include(GoogleTest)
if(HANDD_TSAN)
    add_subdirectory(unit) # the threaded tests only (tests/unit/CMakeLists.txt)
else()
    handd_subdirs()
    # The input fuzz targets (their corpus replays here; libFuzzer builds with HANDD_FUZZ).
    include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/inputs.cmake)
    # Every include of every module against the module table of docs/development.md.
    add_test(NAME Boundaries.IncludesFollowTheModuleTable
             COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                     -P ${PROJECT_SOURCE_DIR}/cmake/check_boundaries.cmake)
endif()
