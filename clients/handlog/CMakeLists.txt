# handlog: live JSON/CSV logging of frames, recording, playback and conversion.
find_package(CLI11 REQUIRED)
add_subdirectory(json)
file(GLOB handlog_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(handlog ${handlog_sources})
handd_expose(handlog ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handlog PRIVATE handd_client handd_wire handd_recording_session handd_frame_json handd_client_flags CLI11::CLI11)
handd_cli_source(main.cpp)
