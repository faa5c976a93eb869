// Log text made safe for a line-oriented log: no byte of a message can start a new line.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace handd::log {

// Newline, carriage return and tab become \n, \r, \t; a backslash becomes \\ (so a client
// that types a literal "\n" cannot pass for an escaped newline); other bytes below 0x20,
// DEL and bytes that are not valid UTF-8 become \xNN; valid UTF-8 is kept as it is.
// Writes at most `capacity` bytes, never cutting an escape or a character in two, and
// returns the length; `truncated` is set when not all of `in` fitted.
std::size_t escapeInto(std::string_view in, char* out, std::size_t capacity, bool& truncated);
std::string escape(std::string_view in);

} // namespace handd::log
