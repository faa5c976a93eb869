# One fuzz target per decoder. With HANDD_FUZZ (clang) they are libFuzzer binaries (see
# `make fuzz`); otherwise plain executables replaying the captures under tests/data (CTest).
if(NOT HANDD_FUZZ AND NOT HANDD_UNIT_TESTS)
    return() # the replays are unit tests: the sanitizer build runs the targets themselves
endif()
add_library(handd_fuzz_seeds STATIC fuzz_seeds.cpp)
handd_expose(handd_fuzz_seeds ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handd_fuzz_seeds PUBLIC handd_fake_core)
add_executable(handd_fuzz_corpus fuzz_corpus_main.cpp)
target_link_libraries(handd_fuzz_corpus PRIVATE handd_fuzz_seeds)

set(HANDD_FUZZ_SECONDS 2 CACHE STRING "Seconds each fuzz target runs in make test")

set(fuzz_targets
    fuzz_cyberglove:handd_drivers_cyberglove
    fuzz_dg5:handd_drivers_fivedt
    fuzz_dg16:handd_drivers_fivedt
    fuzz_flock:handd_drivers_flock
    fuzz_fastrak:handd_drivers_fastrak
    fuzz_ultra:handd_drivers_fivedt
    fuzz_polhemus:handd_drivers_polhemus_usb
    fuzz_trakstar:handd_drivers_trakstar)
foreach(entry IN LISTS fuzz_targets)
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 name)
    list(GET parts 1 lib)
    if(HANDD_FUZZ)
        add_executable(${name} ${name}.cpp)
        target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
        target_link_options(${name} PRIVATE -fsanitize=fuzzer)
        target_link_libraries(${name} PRIVATE ${lib})
        handd_expose(${name} ${CMAKE_CURRENT_SOURCE_DIR})
        # make test's short run of each target (make fuzz runs them longer, by hand).
        add_test(NAME Fuzz.${name}
                 COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzz.sh ${PROJECT_BINARY_DIR}
                         ${HANDD_FUZZ_SECONDS} ${name})
        set_tests_properties(Fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
    else()
        add_executable(${name} ${name}.cpp fuzz_replay_main.cpp)
        target_link_libraries(${name} PRIVATE ${lib} handd_fuzz_seeds)
        add_test(NAME ${name}_replay COMMAND ${name} ${PROJECT_SOURCE_DIR}/tests/data)
        set_tests_properties(${name}_replay PROPERTIES LABELS fuzz TIMEOUT 120)
    endif()
endforeach()

# The file readers' and the server's targets, seeded from tests/fuzz/corpus.
include(${CMAKE_CURRENT_SOURCE_DIR}/inputs.cmake)
