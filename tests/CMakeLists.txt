# The test suite (GoogleTest via CTest) and the benchmarks.
find_package(GTest REQUIRED)
include(GoogleTest)
handd_subdirs()
