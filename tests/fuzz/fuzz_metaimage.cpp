// MetaImage reader (.mha with LOCAL data, raw or zlib-compressed).
#include <cstdint>

#include "fuzz_support.h"
#include "io/volume_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rvx::fuzz::write_scratch("input.mha", data, size);
  auto v = rvx::read_volume_file(path);
  if (v.ok()) (void)v->value_range();
  return 0;
}
