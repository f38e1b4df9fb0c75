// rvx info PATH [--series UID] [--json]: geometry and value range of a volume.
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "io/atomic_file.h"
#include "io/file_types.h"
#include "io/dicom_series.h"
#include "io/volume_io.h"
#include "progress.h"
#include "volume_json.h"

namespace rvx::cmd {

int info(const Args& args) {
  std::string path, series_id;
  bool json = false;
  DicomOptions dicom;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rvx info PATH [--series UID] [--strict-spacing] [--json]\n"
                   "PATH: DICOM folder or file, NIfTI (.nii, .nii.gz) or MetaImage (.mha, .mhd).\n"
                   "Prints dims, spacing_mm, origin_mm, direction (row-major 3x3, LPS), datatype, min,\n"
                   "max and modality.\n";
      return 0;
    }
    if (a == "--json") json = true;
    else if (a == "--strict-spacing") dicom.strict_spacing = true;
    else if (a == "--series") {
      if (i + 1 >= args.size()) return fail("--series: missing value UID");
      series_id = args[++i];
    } else if (!a.empty() && a[0] == '-') return fail(a + ": unknown option (see rvx info --help)");
    else if (path.empty()) path = a;
    else return fail(a + ": only one input may be given");
  }
  if (path.empty()) return fail("info: an input volume is required");

  Result<Volume> volume = Error{""};
  nlohmann::json extra = nlohmann::json::object();
  {
    ProgressBar bar;
    std::error_code ec;
    const std::string ext = file_extension(path);
    const bool itk = is_itk_volume_extension(ext);
    if (!itk && (std::filesystem::is_directory(path, ec) || is_dicom_file(path))) {
      // DICOM goes through the scan here so the series and its notes can be shown too.
      auto scan = scan_dicom(path, bar.control(), dicom);
      if (!scan) return fail(scan.error_value());
      auto stack = select_dicom_stack(*scan, series_id);
      if (!stack) return fail(stack.error_value());
      extra["series_uid"] = (*stack)->series_uid;
      extra["series"] = (*stack)->id;
      extra["notes"] = (*stack)->notes;
      volume = load_dicom_stack(**stack, bar.control());
    } else {
      volume = read_volume(path, series_id, bar.control(), dicom);
    }
  }
  if (!volume) return fail(volume.error_value());
  const auto [lo, hi] = volume->value_range();
  nlohmann::json j = geometry_json(volume->geometry);
  j["datatype"] = volume->datatype_name();
  // NaN and infinite voxels are kept and counted; min/max are of the finite ones (null if none).
  const std::size_t non_finite = volume->non_finite_count();
  const bool any_finite = non_finite < volume->geometry.voxel_count();
  j["min"] = any_finite ? nlohmann::json(lo) : nlohmann::json();
  j["max"] = any_finite ? nlohmann::json(hi) : nlohmann::json();
  if (non_finite) j["non_finite_voxels"] = non_finite;
  if (!volume->modality.empty()) j["modality"] = volume->modality;
  j.update(extra);
  if (json) {
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  const auto& g = volume->geometry;
  std::cout << path << "\n  dims       " << g.dims.x << " x " << g.dims.y << " x " << g.dims.z << "\n  spacing_mm "
            << j["spacing_mm"].dump() << "\n  origin_mm  " << j["origin_mm"].dump() << "\n  direction  "
            << j["direction"].dump() << "\n  datatype   " << volume->datatype_name() << "\n  range      "
            << (any_finite ? (std::ostringstream() << lo << " .. " << hi).str() : std::string("none (no finite voxel)")) << "\n";
  if (non_finite) std::cout << "  non-finite " << non_finite << " voxels (NaN or infinite; rendered transparent)\n";
  if (!volume->modality.empty()) std::cout << "  modality   " << volume->modality << "\n";
  if (extra.contains("series")) std::cout << "  series     " << extra["series"].get<std::string>() << "\n";
  if (extra.contains("notes"))
    for (const auto& n : extra["notes"]) std::cout << "  note: " << n.get<std::string>() << "\n";
  return 0;
}

}  // namespace rvx::cmd
