#pragma once
// Fixed-width text tables for the benches' reports.
#include <string>

namespace rvx {

// `value` with `decimals` digits after the point: fixed(3.14159, 2) == "3.14".
std::string fixed(double value, int decimals = 1);
// A count rounded to a whole number with thousands separators: "1,043,449,344"; "-" below 0 (none).
std::string thousands(double value);
// `text` right-aligned in `width` characters (longer text is kept whole).
std::string cell(const std::string& text, int width);

}  // namespace rvx
