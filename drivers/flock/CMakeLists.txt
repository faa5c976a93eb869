# Ascension Flock of Birds over a serial port: word decoding and framing, FBB control, factory.
handd_module(handd_drivers_flock ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_drivers_api handd_drivers_common handd_drivers_ascension PRIVATE handd_drivers_transport)
