// Capture headers mapped to the fuzz targets' config bits (see each fuzz_*.cpp).
#include "tests/fuzz/fuzz_seeds.hpp"

#include <algorithm>

namespace handd::fuzz {

std::string captureKind(const fake::Capture& c) {
    const auto device = c.header.find("device");
    if (device == c.header.end())
        return "";
    if (device->second == "liberty" || device->second == "patriot")
        return "polhemus";
    if (device->second != "5dt")
        return device->second;
    const auto cfg = fake::configWords(c.header.at("config"));
    return cfg.count("model") && cfg.at("model") == "16" ? "5dt/16" : "5dt/5";
}

std::uint8_t configByte(const fake::Capture& c) {
    const auto config = c.header.find("config");
    if (config == c.header.end())
        return 0;
    auto cfg = fake::configWords(config->second);
    const std::string kind = captureKind(c);
    if (kind == "cyberglove")
        return static_cast<std::uint8_t>((cfg["channels"] == "22" ? 1 : 0) |
                                         (cfg["timestamp"] == "1" ? 2 : 0) |
                                         (cfg["status"] == "1" ? 4 : 0));
    if (kind == "flock") {
        const int range = cfg["range"] == "72" ? 1 : cfg["range"] == "144" ? 2 : 0;
        return static_cast<std::uint8_t>((cfg["format"] == "angles" ? 1 : 0) |
                                         (cfg["group"] == "1" ? 2 : 0) | (range << 2));
    }
    if (kind == "fastrak")
        return cfg["format"] == "ascii" ? 1 : 0;
    if (kind == "5dt-usb")
        return cfg["sensors"] == "5" ? 1 : 0;
    if (kind == "polhemus")
        return cfg["items"] == "8,9,3,7" ? 1 : 0;
    if (kind == "trakstar") {
        const int range = cfg["range"] == "72" ? 1 : cfg["range"] == "144" ? 2 : 0;
        return static_cast<std::uint8_t>((cfg["format"] == "matrix" ? 1 : 0) | (range << 1));
    }
    return 0;
}

std::vector<std::uint8_t> seed(const fake::Capture& c, std::uint8_t config, std::uint8_t chunk) {
    std::vector<std::uint8_t> out(c.bytes.size() + 2);
    out[0] = config;
    out[1] = chunk;
    std::copy(c.bytes.begin(), c.bytes.end(), out.begin() + 2);
    return out;
}

} // namespace handd::fuzz
