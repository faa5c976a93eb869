// What the input fuzz targets share: a broken invariant aborts, so libFuzzer keeps the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace handd::fuzz {

inline void require(bool ok) {
    if (!ok)
        std::abort();
}

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

} // namespace handd::fuzz
