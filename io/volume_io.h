#pragma once
// Volumes from NIfTI (.nii, .nii.gz) and MetaImage (.mha, .mhd) through ITK, in patient LPS mm.
// ITK already converts NIfTI's RAS (qform/sform) to LPS, so the geometry here matches DICOM's.
#include <string>

#include "io/dicom_series.h"
#include "io/load_control.h"
#include "scene/result.h"
#include "scene/volume.h"

namespace rvx {

Result<Volume> read_volume_file(const std::string& path);

// Any volume source: a DICOM folder (scanned recursively) or file, NIfTI or MetaImage.
// `series_id` picks a DICOM series (see io/dicom_series.h); empty: the only one there.
// `dicom` applies to DICOM input (strict spacing).
Result<Volume> read_volume(const std::string& path, const std::string& series_id = {},
                           const LoadControl* control = nullptr, const DicomOptions& dicom = {});

// Writes NIfTI (by extension .nii/.nii.gz) or MetaImage; LPS -> RAS is ITK's job in the header.
Status write_volume_file(const std::string& path, const Volume& volume);

}  // namespace rvx
