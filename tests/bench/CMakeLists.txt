# Benchmarks (Google Benchmark and load tools), run by `make bench`. CTest only checks that the
# tools work (load tools in floor/CMakeLists.txt, model_steps, the model guard: no figures); it
# runs no benchmark.
if(HANDD_BENCH)
    find_package(benchmark REQUIRED)
    add_executable(bench_model bench_model.cpp)
    target_link_libraries(bench_model PRIVATE handd_model benchmark::benchmark)
    # The same cases stepped N times, for valgrind --tool=callgrind (docs/performance.md).
    add_executable(model_steps model_steps.cpp)
    target_link_libraries(model_steps PRIVATE handd_model)
    # A broken driver would profile nothing: its cases set up as the benchmark's (no figures).
    add_test(NAME ModelSteps.Contact15TouchesWithAllSensors
        COMMAND model_steps contact15 10)
    set_tests_properties(ModelSteps.Contact15TouchesWithAllSensors PROPERTIES
        PASS_REGULAR_EXPRESSION
        "^contact15: 10 steps, 20 calls of step\\(\\), 15 sensors touching")
    add_test(NAME ModelSteps.RefusesAnUnknownCase COMMAND model_steps contact16 10)
    set_tests_properties(ModelSteps.RefusesAnUnknownCase PROPERTIES WILL_FAIL TRUE)
    # Every result bit of moving scenes, digested: the step's arithmetic unchanged by a
    # change meant to keep it (another build's flags, a faster code path). A change that
    # means to alter it rewrites model_digests.txt (`model_digest > model_digests.txt`) and
    # says why in docs/performance.md.
    add_executable(model_digest model_digest.cpp)
    target_link_libraries(model_digest PRIVATE handd_model)
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/model_digests.txt model_digests)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
        ${CMAKE_CURRENT_SOURCE_DIR}/model_digests.txt)
    string(STRIP "${model_digests}" model_digests)
    add_test(NAME ModelDigest.MatchesTheCommittedDigests COMMAND model_digest)
    set_tests_properties(ModelDigest.MatchesTheCommittedDigests PROPERTIES
        PASS_REGULAR_EXPRESSION "^${model_digests}\n$" TIMEOUT 120)
    # The profile-guided build (cmake/model_pgo.cmake) puts the functions its training found
    # hot in .text.hot sections: none there means the model was compiled without the counts.
    get_property(model_pgo GLOBAL PROPERTY HANDD_MODEL_PGO_ACTIVE)
    if(model_pgo AND CMAKE_OBJDUMP)
        add_test(NAME ModelPgo.TheModelIsCompiledWithItsProfile
            COMMAND ${CMAKE_OBJDUMP} -h $<TARGET_FILE:handd_model>)
        set_tests_properties(ModelPgo.TheModelIsCompiledWithItsProfile PROPERTIES
            PASS_REGULAR_EXPRESSION "[.]text[.]hot")
    endif()
    if(TARGET handd_frame_json)
        add_executable(bench_frame_json bench_frame_json.cpp)
        target_link_libraries(bench_frame_json PRIVATE handd_frame_json handd_client handd_recording_session
            benchmark::benchmark)
        target_compile_definitions(bench_frame_json PRIVATE
            HANDD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
    endif()
    file(GLOB bench_extra CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
    foreach(extra IN LISTS bench_extra)
        get_filename_component(dir ${extra} DIRECTORY)
        add_subdirectory(${dir})
    endforeach()
endif()
# model_guard.py (make bench's comparison with docs/performance.md) on fixtures, and the
# committed table it reads: Python alone, so also in builds without the benchmarks.
add_test(NAME ModelGuard.ParsesAndCompares
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_model_guard.py)
set_tests_properties(ModelGuard.ParsesAndCompares PROPERTIES TIMEOUT 60)
