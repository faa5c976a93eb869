// HidStream: one report per read, output reports per write.
#include "drivers/transport/hid_stream.hpp"

namespace handd::drivers::transport {

HidStream::HidStream(std::unique_ptr<HidDevice> device)
    : device_(std::move(device)) {}

HidStream::~HidStream() {
    close();
}

std::size_t HidStream::read(std::span<std::byte> buffer, std::chrono::milliseconds timeout) {
    return device_->readReport(
        std::span(reinterpret_cast<std::uint8_t*>(buffer.data()), buffer.size()), timeout);
}

void HidStream::write(std::span<const std::byte> data) {
    device_->writeReport(
        std::span(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()));
}

void HidStream::close() {
    if (device_)
        device_->close();
}

void HidStream::discardInput() {
    std::uint8_t sink[256];
    for (int i = 0; i < 64; ++i)
        if (device_->readReport(sink, std::chrono::milliseconds{0}) == 0)
            return;
}

} // namespace handd::drivers::transport
