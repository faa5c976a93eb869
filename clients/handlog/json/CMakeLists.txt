# handd_frame_json: protobuf's canonical JSON of a Frame without reflection, and the
# reflection printer handlog keeps for every other message.
handd_module(handd_frame_json ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC handd_proto)
