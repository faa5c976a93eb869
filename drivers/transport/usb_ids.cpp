// Id lists, the "no such device" message, and the choice of endpoints from a descriptor.
#include <cstdio>

#include "drivers/transport/usb_endpoints.hpp"

namespace handd::drivers::transport {

namespace {

std::string hex4(std::uint16_t v) {
    char text[8];
    std::snprintf(text, sizeof text, "%04x", v);
    return text;
}

} // namespace

std::string idList(const UsbMatch& match) {
    std::string vendors;
    std::string products;
    for (const UsbProduct& p : match.products) {
        const std::string v = hex4(p.vendor);
        if (vendors.find(v) == std::string::npos)
            vendors += (vendors.empty() ? "" : "|") + v;
        const std::string id = hex4(p.product);
        if (products.find(id) == std::string::npos)
            products += (products.empty() ? "" : "|") + id;
    }
    return "VID " + vendors + ", PID " + products;
}

std::string noDeviceMessage(const UsbMatch& match, const std::string& node_hint) {
    std::string which = match.what + " (" + idList(match);
    if (!match.serial.empty())
        which += ", serial " + match.serial;
    if (!match.port.empty())
        which += ", port " + match.port;
    return "no " + which + ") found; is it plugged in, and may this user open " + node_hint +
           "? see systemd/70-handd.rules";
}

std::optional<Endpoint> pickEndpoint(std::span<const Endpoint> available, std::uint8_t address) {
    for (const Endpoint& e : available)
        if (e.address == address)
            return e;
    const bool in = (address & 0x80) != 0;
    for (const Endpoint& e : available)
        if (e.in() == in && e.type == TransferType::Bulk)
            return e;
    for (const Endpoint& e : available)
        if (e.in() == in)
            return e;
    return std::nullopt;
}

} // namespace handd::drivers::transport
