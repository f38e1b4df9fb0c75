// Classification tables (JSON).
#include <cstdint>
#include <string>

#include "io/transfer_function_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto tf = rvx::parse_transfer_function(text, "fuzz.json");
  if (tf.ok()) (void)tf->validate();
  return 0;
}
