# handview: the OpenGL render client (GLFW window, or offscreen snapshots through EGL).
find_package(CLI11 REQUIRED)
find_package(glfw3 REQUIRED)
add_subdirectory(scene)
add_subdirectory(stream)
add_subdirectory(image)
add_subdirectory(gl)
file(GLOB handview_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(handview ${handview_sources})
handd_expose(handview ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handview PRIVATE handd_view_stream handd_view_gl handd_view_image
    handd_client handd_recording_session handd_client_flags glfw CLI11::CLI11)
handd_cli_source(main.cpp)
