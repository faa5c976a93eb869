# handd_view_gl: draws a FrameScene and the overlay with OpenGL 3.3 core, on screen (the
# caller's context) or offscreen through EGL on Mesa's surfaceless platform.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
handd_module(handd_view_gl ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_view_scene OpenGL::OpenGL OpenGL::EGL)
# GLVND's libOpenGL exports every core entry point: no loader needed.
target_compile_definitions(handd_view_gl PUBLIC GL_GLEXT_PROTOTYPES)
# Renderer::Gl holds this file's own mesh type: included into a unity batch, GCC takes that
# for a header defining a type with internal-linkage parts (-Wsubobject-linkage).
set_source_files_properties(renderer.cpp DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
