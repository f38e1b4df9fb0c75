// Label tables: the first byte picks JSON, mricron's .txt or its 768-byte .lut.
#include <cstdint>
#include <string>

#include "io/label_table_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  switch (data[0] % 3) {
    case 0: (void)rvx::parse_label_table_json(text, "fuzz.json", -1000.0, 3000.0); break;
    case 1: (void)rvx::parse_mricron_text(text, "fuzz.txt"); break;
    default: {
      rvx::LabelTable table;
      (void)rvx::apply_mricron_lut(text, "fuzz.lut", table);
    }
  }
  return 0;
}
