#include "bench/table_text.h"

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>

namespace rvx {

std::string fixed(double v, int decimals) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(decimals) << v;
  return o.str();
}

std::string thousands(double v) {
  if (v < 0) return "-";
  std::string s = std::to_string(std::uint64_t(std::llround(v)));
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
  return s;
}

std::string cell(const std::string& s, int w) {
  return int(s.size()) < w ? std::string(std::size_t(w) - s.size(), ' ') + s : s;
}

}  // namespace rvx
