// Log text made safe for a line-oriented log: control bytes and broken UTF-8 escaped.
#include "daemon/log/escape.hpp"

#include <array>

namespace handd::log {
namespace {

// Length of the valid UTF-8 sequence starting at in[i] (1..4), or 0 when it is not one.
// Overlong forms, surrogates and code points above U+10FFFF are not valid.
std::size_t utf8Length(std::string_view in, std::size_t i) {
    const auto b0 = static_cast<unsigned char>(in[i]);
    std::size_t n = 0;
    unsigned min = 0;
    unsigned cp = 0;
    if (b0 >= 0xC2 && b0 <= 0xDF) {
        n = 2, cp = b0 & 0x1Fu, min = 0x80;
    } else if (b0 >= 0xE0 && b0 <= 0xEF) {
        n = 3, cp = b0 & 0x0Fu, min = 0x800;
    } else if (b0 >= 0xF0 && b0 <= 0xF4) {
        n = 4, cp = b0 & 0x07u, min = 0x10000;
    } else {
        return 0;
    }
    if (i + n > in.size())
        return 0;
    for (std::size_t k = 1; k < n; ++k) {
        const auto b = static_cast<unsigned char>(in[i + k]);
        if ((b & 0xC0u) != 0x80u)
            return 0;
        cp = (cp << 6) | (b & 0x3Fu);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        return 0;
    return n;
}

} // namespace

std::size_t escapeInto(std::string_view in, char* out, std::size_t capacity, bool& truncated) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::size_t w = 0;
    truncated = false;
    for (std::size_t i = 0; i < in.size();) {
        const auto c = static_cast<unsigned char>(in[i]);
        std::array<char, 4> esc{};
        std::size_t esc_len = 0;
        std::size_t take = 1; // input bytes this step consumes
        if (c == '\n' || c == '\r' || c == '\t' || c == '\\') {
            esc = {'\\', c == '\n' ? 'n' : c == '\r' ? 'r' : c == '\t' ? 't' : '\\'};
            esc_len = 2;
        } else if (c < 0x20 || c == 0x7F) {
            esc = {'\\', 'x', kHex[c >> 4], kHex[c & 0xF]};
            esc_len = 4;
        } else if (c >= 0x80) {
            take = utf8Length(in, i);
            if (take == 0) {
                esc = {'\\', 'x', kHex[c >> 4], kHex[c & 0xF]};
                esc_len = 4;
                take = 1;
            }
        }
        const std::size_t need = esc_len > 0 ? esc_len : take;
        if (w + need > capacity) {
            truncated = true;
            break;
        }
        if (esc_len > 0) {
            for (std::size_t k = 0; k < esc_len; ++k)
                out[w++] = esc[k];
        } else {
            for (std::size_t k = 0; k < take; ++k)
                out[w++] = in[i + k];
        }
        i += take;
    }
    return w;
}

std::string escape(std::string_view in) {
    std::string out(in.size() * 4, '\0');
    bool truncated = false;
    out.resize(escapeInto(in, out.data(), out.size(), truncated));
    return out;
}

} // namespace handd::log
