// UsbStream: ByteStream calls mapped onto the endpoints' reads and writes.
#include "drivers/transport/usb_stream.hpp"

namespace handd::drivers::transport {

UsbStream::UsbStream(std::unique_ptr<UsbEndpoints> device, Endpoint out, Endpoint in,
                     std::chrono::milliseconds write_timeout)
    : device_(std::move(device))
    , out_(out)
    , in_(in)
    , write_timeout_(write_timeout) {}

UsbStream::~UsbStream() {
    close();
}

std::size_t UsbStream::read(std::span<std::byte> buffer, std::chrono::milliseconds timeout) {
    return device_->read(
        in_, std::span(reinterpret_cast<std::uint8_t*>(buffer.data()), buffer.size()), timeout);
}

void UsbStream::write(std::span<const std::byte> data) {
    device_->write(out_, std::span(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()),
                   write_timeout_);
}

void UsbStream::close() {
    if (device_)
        device_->close();
}

void UsbStream::discardInput() {
    std::uint8_t sink[512];
    // A device that streams never goes quiet: bounded, like a serial port's flush.
    for (int i = 0; i < 64; ++i)
        if (device_->read(in_, sink, std::chrono::milliseconds{1}) == 0)
            return;
}

} // namespace handd::drivers::transport
