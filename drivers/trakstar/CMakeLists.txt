#Ascension trakSTAR / medSAFE / driveBAY over USB(libusb bulk) : the Flock command set's records,
#polled; decoder, control, factory.
handd_module(handd_drivers_trakstar ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC handd_drivers_api
                 handd_drivers_common handd_drivers_ascension PRIVATE handd_drivers_transport)
