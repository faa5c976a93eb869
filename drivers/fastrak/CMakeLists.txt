# Polhemus Fastrak over a serial port: binary and ASCII record framing, control, factory.
handd_module(handd_drivers_fastrak ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_drivers_api handd_drivers_common PRIVATE handd_drivers_transport)
