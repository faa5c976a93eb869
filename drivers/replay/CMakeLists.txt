# The input recording format (writer, reader) and the playback of a recording.
handd_module(handd_drivers_replay ${CMAKE_CURRENT_SOURCE_DIR} Threads::Threads)
target_include_directories(handd_drivers_replay PUBLIC ${PROJECT_SOURCE_DIR}/drivers/include)
