#pragma once
// Strict parsers for command-line values, the one place the command line turns text into
// numbers: the whole string must be the value (no trailing junk, no hexadecimal, no leading
// whitespace or '+'), finite, and in range for its type.
#include <glm/glm.hpp>

#include <optional>
#include <string>

namespace rvx {

// A finite decimal number, e.g. "0.5", "-3", "1e-3".
std::optional<double> parse_number(const std::string& text);
// A decimal integer that fits an int.
std::optional<int> parse_int(const std::string& text);
// "WxH", each side 1..max_side.
std::optional<glm::ivec2> parse_size(const std::string& text, int max_side);
// "#RRGGBB" -> colour in 0..1.
std::optional<glm::vec3> parse_hex_color(const std::string& text);

}  // namespace rvx
