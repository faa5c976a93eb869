# drivers: the driver interfaces, and every subfolder with a CMakeLists.txt (one a device).
# Drivers turn bytes into timestamped samples and know nothing of daemon/.

# HANDD_FUZZ (clang only): coverage for libFuzzer in every driver library (tests/fuzz).
option(HANDD_FUZZ "Build the decoder fuzz targets with libFuzzer (clang)" OFF)
if(HANDD_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The interfaces depend on the standard library and the clock only (Monado's rule).
add_library(handd_drivers_api INTERFACE)
target_include_directories(handd_drivers_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(handd_drivers_api INTERFACE handd_clock)

handd_subdirs()
