# handd_client: connect, handshake, frame stream, control; recordings of received messages.
handd_module(handd_client ${CMAKE_CURRENT_SOURCE_DIR} handd_server handd_proto)
