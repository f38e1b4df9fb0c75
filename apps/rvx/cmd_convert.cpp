// rvx convert INPUT [--series UID] OUT.nii.gz: a volume (DICOM series included) to NIfTI.
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "io/atomic_file.h"
#include "io/file_types.h"
#include "io/volume_io.h"
#include "progress.h"

namespace rvx::cmd {

int convert(const Args& args) {
  std::vector<std::string> paths;
  std::string series_id;
  DicomOptions dicom;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rvx convert INPUT [--series UID] [--strict-spacing] OUT.nii[.gz]\n"
                   "Writes the volume as NIfTI (LPS -> RAS in the header; voxel values unchanged, HU for\n"
                   "CT). INPUT: DICOM folder or file, NIfTI or MetaImage. OUT may also be .mha/.mhd.\n";
      return 0;
    }
    if (a == "--strict-spacing") {
      dicom.strict_spacing = true;
    } else if (a == "--series") {
      if (i + 1 >= args.size()) return fail("--series: missing value UID");
      series_id = args[++i];
    } else if (!a.empty() && a[0] == '-') return fail(a + ": unknown option (see rvx convert --help)");
    else paths.push_back(a);
  }
  if (paths.size() != 2) return fail("convert: expected INPUT and OUT.nii.gz");
  const std::string& out = paths[1];
  if (auto why = check_output_path(out, kItkVolumeExtensionList); !why.empty()) return fail("output " + why);
  namespace fs = std::filesystem;

  Result<Volume> volume = Error{""};
  {
    ProgressBar bar;
    volume = read_volume(paths[0], series_id, bar.control(), dicom);
  }
  if (!volume) return fail(volume.error_value());
  if (auto st = write_volume_file(out, *volume); !st) return fail(st.error_value());
  const auto& g = volume->geometry;
  std::cout << "wrote " << fs::absolute(out).string() << " (" << g.dims.x << "x" << g.dims.y << "x" << g.dims.z << ", "
            << volume->datatype_name() << ")\n";
  return 0;
}

}  // namespace rvx::cmd
