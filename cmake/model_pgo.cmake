# handd_model_pgo(): the model compiled with GCC's profile feedback, from a profile this build
# trains itself (docs/performance.md, "Eighth round").
#
# A twin of handd_model, from the same sources with the same flags plus -fprofile-generate,
# steps the digest's moving scenes (tests/bench/model_digest.cpp: fingers flexing through a
# slab and through 100 and 1,000 objects of all three shapes, in contact, coupled and grasp
# modes, one hand and two). The benchmarks' cases are not in it: they time code trained on
# other motions. Each of the twin's objects is compiled under the name of the model's
# (cmake/model_pgo_cc.sh), so its counts (.gcda) are written where the model's object looks
# for them; then handd_model compiles with -fprofile-use. The feedback changes what is
# inlined, unrolled and laid out where, and no floating-point operation
# (ModelDigest.MatchesTheCommittedDigests checks the result bits). The model is deterministic
# and the training single-threaded, run in an empty environment with the address space laid
# out alike where setarch -R may, so the counts, and the objects, are the same on every build
# of one tree.
#
# Only GCC from 11 (the -dumpbase this relies on), only the optimised single-configuration
# builds, never the sanitizers' (their instrumentation and the profile's do not mix).
# -DHANDD_MODEL_PGO=OFF builds without.
option(HANDD_MODEL_PGO "Build the model with profile feedback from its own training run" ON)

function(handd_model_pgo)
    if(NOT HANDD_MODEL_PGO OR HANDD_SANITIZE OR HANDD_TSAN OR CMAKE_CROSSCOMPILING
       OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU" OR CMAKE_CXX_COMPILER_VERSION VERSION_LESS 11
       OR NOT CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
        return()
    endif()
    set(model handd_model)
    set(twin handd_model_training)
    get_target_property(sources ${model} SOURCES)
    add_library(${twin} STATIC EXCLUDE_FROM_ALL ${sources})
    # Every property that shapes the compiled code, as the model has it: a function whose code
    # differs between the two would find no counts of its own (-Wcoverage-mismatch).
    foreach(property INCLUDE_DIRECTORIES COMPILE_OPTIONS COMPILE_DEFINITIONS COMPILE_FEATURES
                     LINK_LIBRARIES UNITY_BUILD UNITY_BUILD_BATCH_SIZE CXX_STANDARD
                     CXX_STANDARD_REQUIRED CXX_EXTENSIONS POSITION_INDEPENDENT_CODE)
        get_target_property(value ${model} ${property})
        if(NOT value STREQUAL "value-NOTFOUND")
            set_property(TARGET ${twin} PROPERTY ${property} "${value}")
        endif()
    endforeach()
    # GCC's instrumented loops raise -Waggressive-loop-optimizations where the plain compile
    # does not (a counter's bound it cannot see): the twin's code is never shipped.
    target_compile_options(${twin} PRIVATE -fprofile-generate -fprofile-update=single -Wno-error
        -Wno-aggressive-loop-optimizations)
    # No compiler cache for either: ccache rewrites paths in one compile and not the other
    # (it does not take -dumpbase), and a function whose source file reads differently finds
    # no counts (-Wcoverage-mismatch).
    set_property(TARGET ${twin} PROPERTY CXX_COMPILER_LAUNCHER
        /bin/sh ${PROJECT_SOURCE_DIR}/cmake/model_pgo_cc.sh)
    set_property(TARGET ${model} PROPERTY CXX_COMPILER_LAUNCHER "")
    target_link_options(${twin} INTERFACE -fprofile-generate)

    set(driver ${twin}_digest)
    add_executable(${driver} EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/tests/bench/model_digest.cpp)
    # Every object of the twin, even one the driver calls nothing of: GCC writes counts only
    # for the objects a program holds, and a model object with none fails -Wmissing-profile
    # (built without unity batches, calibration.cpp's would be one).
    target_link_libraries(${driver} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${twin}>")
    target_include_directories(${driver} PRIVATE
        $<TARGET_PROPERTY:${model},INTERFACE_INCLUDE_DIRECTORIES>)

    set(digest ${CMAKE_CURRENT_BINARY_DIR}/${model}_profile.h)
    add_custom_command(OUTPUT ${digest}
        COMMAND ${CMAKE_COMMAND}
            -DDIGEST=$<TARGET_FILE:${driver}>
            -DCOUNTS=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/${model}.dir
            -DHEADER=${digest}
            -P ${PROJECT_SOURCE_DIR}/cmake/model_pgo_train.cmake
        DEPENDS ${driver}
            ${PROJECT_SOURCE_DIR}/cmake/model_pgo_train.cmake
            ${PROJECT_SOURCE_DIR}/cmake/model_pgo_cc.sh
        COMMENT "Training the model's profile (cmake/model_pgo.cmake)"
        VERBATIM)
    add_custom_target(${model}_profile DEPENDS ${digest})
    # The model's objects compile after the training. They include a header that holds the
    # counts' SHA-256 and nothing else, rewritten only when the counts change: a new training
    # (other scenes, another compiler) recompiles the model, the same counts do not.
    add_dependencies(${model} ${model}_profile)
    target_compile_options(${model} PRIVATE -include ${digest})
    # -fprofile-partial-training: code the training never ran is optimised as without a
    # profile, not shrunk as if it were cold (a path the scenes miss stays fast).
    target_compile_options(${model} PRIVATE -fprofile-use -fprofile-partial-training)
    set_property(GLOBAL PROPERTY HANDD_MODEL_PGO_ACTIVE TRUE)
endfunction()
