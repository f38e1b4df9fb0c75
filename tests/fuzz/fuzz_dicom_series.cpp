// DICOM series assembly: the input is split at "\n--\n" into up to 6 files of one folder, which
// is scanned and every loadable stack loaded (sorting, spacing, tilt, duplicates, resampling).
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "fuzz_support.h"
#include "io/dicom_series.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const fs::path dir = rvx::fuzz::scratch_dir() / "series";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir, ec);
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (int n = 0; n < 6 && !rest.empty(); ++n) {
    const auto cut = rest.find("\n--\n");
    const std::string_view part = n == 5 ? rest : rest.substr(0, cut);
    rvx::fuzz::write_scratch("series/f" + std::to_string(n) + ".dcm", reinterpret_cast<const std::uint8_t*>(part.data()),
                             part.size());
    if (cut == std::string_view::npos || n == 5) break;
    rest.remove_prefix(cut + 4);
  }
  auto scan = rvx::scan_dicom(dir.string());
  if (!scan) return 0;
  for (const auto& stack : scan->stacks)
    if (stack.loadable()) (void)rvx::load_dicom_stack(stack);
  return 0;
}
