#include "cli/parse.h"

#include <charconv>
#include <cmath>

namespace rvx {

std::optional<double> parse_number(const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  // from_chars takes no leading whitespace or '+', and (in its general format) no hexadecimal.
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> parse_int(const std::string& text) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

std::optional<glm::ivec2> parse_size(const std::string& text, int max_side) {
  const auto x = text.find('x');
  if (x == std::string::npos) return std::nullopt;
  const auto w = parse_int(text.substr(0, x));
  const auto h = parse_int(text.substr(x + 1));
  if (!w || !h || *w <= 0 || *h <= 0 || *w > max_side || *h > max_side) return std::nullopt;
  return glm::ivec2(*w, *h);
}

std::optional<glm::vec3> parse_hex_color(const std::string& text) {
  if (text.size() != 7 || text[0] != '#') return std::nullopt;
  glm::vec3 c;
  for (int i = 0; i < 3; ++i) {
    unsigned byte = 0;
    const char* first = text.data() + 1 + 2 * i;
    const auto [ptr, ec] = std::from_chars(first, first + 2, byte, 16);
    if (ec != std::errc() || ptr != first + 2) return std::nullopt;
    c[i] = float(byte) / 255.f;
  }
  return c;
}

}  // namespace rvx
