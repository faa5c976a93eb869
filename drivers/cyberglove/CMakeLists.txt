# CyberGlove I/II over a serial port: framing (decoder), start-up and poll control, factory.
handd_module(handd_drivers_cyberglove ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_drivers_api handd_drivers_common PRIVATE handd_drivers_transport)
