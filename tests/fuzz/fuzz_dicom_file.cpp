// One DICOM file: parsing, the geometry checks and the pixel decode (DCMTK, GDCM for JPEG 2000).
#include <cstdint>

#include "fuzz_support.h"
#include "io/dicom_series.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rvx::fuzz::write_scratch("input.dcm", data, size);
  auto scan = rvx::scan_dicom(path);
  if (!scan) return 0;
  for (const auto& stack : scan->stacks)
    if (stack.loadable()) (void)rvx::load_dicom_stack(stack);
  return 0;
}
