# handd: one build for the model, daemon, drivers, clients, tools, tests and benchmarks.
cmake_minimum_required(VERSION 3.25)
project(handd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HANDD_WERROR "Treat warnings as errors" OFF)
option(HANDD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HANDD_TSAN "Build with ThreadSanitizer (make test-tsan)" OFF)
option(HANDD_TESTS "Build the test suite" ON)
option(HANDD_BENCH "Build the benchmarks" ON)
# Off in make test's release build: the unit tests and the decoders' capture replays run in the
# sanitizer build, where they find more (docs/development.md, "The test suite").
option(HANDD_UNIT_TESTS "Build the unit tests and the fuzz targets' capture replays" ON)
option(HANDD_LLD "Link with lld when the compiler can use it" ON)
option(HANDD_UNITY "Compile each library module as unity batches (cmake/handd_module.cmake)" ON)

add_compile_options(-Wall -Wextra -Wshadow -Wpedantic)
if(HANDD_WERROR)
    add_compile_options(-Werror)
endif()
if(HANDD_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
    # For the few tests whose figures ASan changes (its quarantine holds freed memory); GCC
    # alone says __SANITIZE_ADDRESS__.
    add_compile_definitions(HANDD_ASAN=1)
    # ASan slows the readers' decoding: tests that pace themselves on the clock slow by 2.
    add_compile_definitions(HANDD_SANITIZER_SLOWDOWN=2)
endif()
if(HANDD_TSAN)
    if(HANDD_SANITIZE)
        message(FATAL_ERROR "HANDD_TSAN and HANDD_SANITIZE exclude each other")
    endif()
    # -Wno-tsan: Asio's handler fences (std_fenced_block) are invisible to TSan, which GCC
    # warns about; Asio's completions are ordered by its own mutexes too, which TSan sees.
    # handd's own code uses no standalone fence.
    add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
    # Tests that pace themselves on the clock slow down by this factor under TSan.
    add_compile_definitions(HANDD_SANITIZER_SLOWDOWN=4)
    add_link_options(-fsanitize=thread)
endif()

# lld links the hundred-odd test executables much faster than GNU ld, which counts in each of
# `make test`'s three builds; the binaries are the same otherwise.
if(HANDD_LLD)
    include(CheckLinkerFlag)
    check_linker_flag(CXX -fuse-ld=lld HANDD_HAVE_LLD)
    if(HANDD_HAVE_LLD)
        add_link_options(-fuse-ld=lld)
    endif()
endif()

find_package(glm REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED) # tls:// endpoints: handd_server, handd_client

include(cmake/handd_module.cmake)
include(cmake/subdirs.cmake)

# Standalone Asio (header-only) as every target that uses it compiles it.
add_library(handd_asio INTERFACE)
target_compile_definitions(handd_asio INTERFACE ASIO_STANDALONE ASIO_NO_DEPRECATED)

add_subdirectory(proto)
add_subdirectory(os)
add_subdirectory(tls)
add_subdirectory(wire)
add_subdirectory(pacing)
add_subdirectory(model)
add_subdirectory(messages)
add_subdirectory(recording)
add_subdirectory(drivers)
add_subdirectory(config)
add_subdirectory(daemon)
add_subdirectory(clients)
add_subdirectory(tools)

include(cmake/install.cmake)
include(cmake/package.cmake)

if(HANDD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
