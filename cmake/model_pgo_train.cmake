# cmake -DDIGEST= -DCOUNTS= -DHEADER= -P model_pgo_train.cmake: runs the instrumented model
# (cmake/model_pgo.cmake), whose counts land beside the model's objects, under COUNTS, and
# writes their SHA-256 into HEADER when it changed.
foreach(var DIGEST COUNTS HEADER)
    if(NOT DEFINED ${var})
        message(FATAL_ERROR "model_pgo_train.cmake: -D${var}= is required")
    endif()
endforeach()

# GCC adds to the counts a .gcda already holds: each training starts from none.
file(GLOB_RECURSE old ${COUNTS}/*.gcda)
if(old)
    file(REMOVE ${old})
endif()

# Value profiles record addresses (a copy's alignment): with the address space laid out alike
# every run (setarch -R) and the stack starting alike (an empty environment: its size moves the
# stack), the counts are the same on every build of one tree.
set(fixed "")
find_program(ENV_PROGRAM env)
if(ENV_PROGRAM)
    set(fixed ${ENV_PROGRAM} -i)
endif()
find_program(SETARCH setarch)
if(SETARCH)
    execute_process(COMMAND ${SETARCH} ${CMAKE_HOST_SYSTEM_PROCESSOR} -R true
        RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
        list(APPEND fixed ${SETARCH} ${CMAKE_HOST_SYSTEM_PROCESSOR} -R)
    endif()
endif()

execute_process(COMMAND ${fixed} ${DIGEST} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "model_pgo_train.cmake: ${DIGEST} failed (${rc})")
endif()

file(GLOB_RECURSE counts RELATIVE ${COUNTS} ${COUNTS}/*.gcda)
if(NOT counts)
    message(FATAL_ERROR "model_pgo_train.cmake: the training wrote no counts under ${COUNTS}")
endif()
list(SORT counts)
set(text "// The model's training counts by their SHA-256 (cmake/model_pgo.cmake): no code.\n")
foreach(count IN LISTS counts)
    file(SHA256 ${COUNTS}/${count} sum)
    string(APPEND text "// ${sum} ${count}\n")
endforeach()
set(before "")
if(EXISTS ${HEADER})
    file(READ ${HEADER} before)
endif()
if(NOT before STREQUAL text)
    file(WRITE ${HEADER} "${text}")
endif()
