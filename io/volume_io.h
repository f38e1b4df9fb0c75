#pragma once
// Volumes from NIfTI (.nii, .nii.gz) and MetaImage (.mha, .mhd) through ITK, in patient LPS mm.
// ITK already converts NIfTI's RAS (qform/sform) to LPS, so the geometry here matches DICOM's.
#include <string>

#include "scene/result.h"
#include "scene/volume.h"

namespace rvx {

Result<Volume> read_volume_file(const std::string& path);

// Writes NIfTI (by extension .nii/.nii.gz) or MetaImage; LPS -> RAS is ITK's job in the header.
Status write_volume_file(const std::string& path, const Volume& volume);

}  // namespace rvx
