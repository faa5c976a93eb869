// RGBA8 images to and from PNG files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace handd::view {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba; // rows from the top
    const std::uint8_t* at(int x, int y) const {
        return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(x)) *
                                 4;
    }
};

// Throw std::runtime_error naming the file.
void writePng(const std::string& path, const Image& image);
Image readPng(const std::string& path);

} // namespace handd::view
