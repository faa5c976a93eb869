// A 5x7 bitmap font of printable ASCII for handview's overlay (no font files needed).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace handd::view {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = 6; // columns per character, spacing included
inline constexpr int kLineAdvance = 10; // rows per line

// Row r (0 = top) of a glyph; bit (4 - c) is column c. Characters outside ' '..'~' draw
// as '?'.
using Glyph = std::array<std::uint8_t, kGlyphHeight>;
const Glyph& glyph(char c);

// Width in pixels of `text` drawn at `scale` pixels per font pixel.
inline int textWidth(std::string_view text, int scale) {
    return static_cast<int>(text.size()) * kGlyphAdvance * scale;
}

} // namespace handd::view
