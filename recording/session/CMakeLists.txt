# handd_recording_session: session recordings (handlog --record, handview's replay and
# snapshots): a magic line, then the delimited ServerMessages a client received.
handd_module(handd_recording_session ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC handd_proto PRIVATE handd_wire handd_os)
