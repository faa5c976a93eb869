# 5DT Data Glove 5 / 16 over a serial port and the Data Glove Ultra over USB HID: framing,
# control, factory for each.
handd_module(handd_drivers_fivedt ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_drivers_api handd_drivers_common PRIVATE handd_drivers_transport)
