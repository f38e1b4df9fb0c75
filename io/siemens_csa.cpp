#include "io/siemens_csa.h"

#include <cstdint>
#include <cstring>

namespace rvx {

Result<std::map<std::string, std::vector<std::string>>> parse_siemens_csa(std::string_view b) {
  // "SV10" \4\3\2\1, uint32 element count, uint32 (77); per element: name[64], int32 vm,
  // char vr[4], int32 syngodt, int32 item count, int32 (77 or 205); per item: 4 int32 whose
  // second is the value length, then the value padded to 4 bytes. Little endian throughout.
  if (b.size() < 16 || b.substr(0, 4) != "SV10")
    return Error{"Siemens CSA header is not in the SV10 layout"};
  std::size_t pos = 8;
  auto u32 = [&](std::uint32_t& v) {
    if (b.size() - pos < 4) return false;
    std::memcpy(&v, b.data() + pos, 4);
    pos += 4;
    return true;
  };
  std::uint32_t count = 0, unused = 0;
  u32(count), u32(unused);
  if (count > 1000) return Error{"Siemens CSA header claims " + std::to_string(count) + " elements"};
  std::map<std::string, std::vector<std::string>> out;
  for (std::uint32_t e = 0; e < count; ++e) {
    if (b.size() - pos < 84) return Error{"Siemens CSA header ends inside element " + std::to_string(e)};
    std::string name(b.data() + pos, strnlen(b.data() + pos, 64));
    pos += 64;
    std::uint32_t vm = 0, syngodt = 0, items = 0, check = 0;
    u32(vm);
    pos += 4;  // vr
    u32(syngodt), u32(items), u32(check);  // the 84 bytes were checked above
    if (items > 10000) return Error{"Siemens CSA element " + name + " claims " + std::to_string(items) + " items"};
    auto& values = out[name];
    for (std::uint32_t i = 0; i < items; ++i) {
      std::uint32_t x[4];
      for (auto& v : x)
        if (!u32(v)) return Error{"Siemens CSA header ends inside element " + name};
      const std::uint32_t len = x[1];
      const std::size_t padded = (std::size_t(len) + 3) / 4 * 4;
      if (padded > b.size() - pos) return Error{"Siemens CSA element " + name + " is longer than the header"};
      std::string v(b.data() + pos, len);
      pos += padded;
      while (!v.empty() && (v.back() == '\0' || v.back() == ' ')) v.pop_back();
      if (!v.empty()) values.push_back(v);
    }
  }
  return out;
}

}  // namespace rvx
