# handd_module(NAME DIR DEPS...): a static library from every .cpp of one folder.
# Globbing keeps each module's file list in its folder; CONFIGURE_DEPENDS re-globs on build.
function(handd_module name dir)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARGN})
    if(NOT sources)
        set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
        target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
    endif()
endfunction()
