// NIfTI reader (header checks, gzip, voxel conversion, ITK's geometry) on one file; gzip input
// (magic 1f 8b) is read as .nii.gz.
#include <cstdint>

#include "fuzz_support.h"
#include "io/volume_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool gz = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const std::string path = rvx::fuzz::write_scratch(gz ? "input.nii.gz" : "input.nii", data, size);
  auto v = rvx::read_volume_file(path);
  if (v.ok()) (void)v->value_range();
  return 0;
}
