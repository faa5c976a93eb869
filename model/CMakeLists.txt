# The contact model: pure, deterministic; depends on GLM only.
handd_module(handd_model ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC glm::glm)
# The step is the daemon's hot loop: -O3 made contact15 0.88 and objects100 0.77 of -O2, and
# math errno and trapping math are never read here (sqrt inlines without its errno branch).
# None of these changes a result bit: without -mfma GCC contracts nothing, and it reorders
# no floating-point sum without -ffast-math (ModelDigest.MatchesTheCommittedDigests checks).
# Debug builds keep their own -O (the ASan one: below).
target_compile_options(handd_model PRIVATE
    $<$<CONFIG:RelWithDebInfo,Release>:-O3 -fno-math-errno -fno-trapping-math>)
# Under ASan + UBSan -O2 rather than the build's -O1 (glm's small functions inlined): the
# model's tests ran in 0.77-0.79 of the time, the daemons of the integration tests step it.
if(HANDD_SANITIZE)
    target_compile_options(handd_model PRIVATE -O2)
endif()
# And with profile feedback from a training run of its own (cmake/model_pgo.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/model_pgo.cmake)
handd_model_pgo()
