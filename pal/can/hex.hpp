#pragma once
// Strict hex parsing shared by the URL, filter and cansend-syntax parsers.
#include <cstdint>
#include <optional>
#include <string_view>

namespace pal::can {

// 1..8 hex digits, nothing else; nullopt otherwise.
std::optional<uint32_t> parse_hex_u32(std::string_view text);

// One hex digit's value, or -1.
int hex_digit(char c);

}  // namespace pal::can
