# Transports: serial ports (and ptys) through standalone Asio as ByteStreams; USB devices
# through libusb (UsbEndpoints) and HID devices through hidapi (HidDevice), each with a
# ByteStream adapter for the device runner.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
handd_module(handd_drivers_transport ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_drivers_api PRIVATE handd_asio Threads::Threads PkgConfig::LIBUSB PkgConfig::HIDAPI)
