#pragma once
// DICOM Secondary Capture (SC Image Storage, 1.2.840.10008.5.1.4.1.1.7) of a rendered RGB image,
// through DCMTK: a new series in the source study, so that the picture files next to the
// patient's images in the PACS. It carries the source's patient and study identifiers (when the
// volume came from DICOM), new Series and SOP Instance UIDs, conversion type WSD (workstation),
// image type DERIVED\SECONDARY, the derivation description, a reference to a source image, and
// the patient orientation of the image's rows and columns.
#include <optional>
#include <string>

#include "io/png.h"
#include "scene/patient_study.h"
#include "scene/result.h"
#include "scene/scene_description.h"
#include "scene/volume.h"

namespace rvx {

struct SecondaryCaptureInfo {
  // The study to join; none (a NIfTI source): a new study, identified by the fields below.
  std::optional<PatientStudy> source;
  // Override or supply the patient's name and ID (an anonymised label); empty: the source's.
  std::string patient_name, patient_id;
  std::string series_description = "RenderVox 3D rendering";
  int series_number = 900;
  // What the image shows and how it was made, e.g. "Hybrid volume and surface ray casting of
  // series 3 (T1), classification mr-brain, anterior view".
  std::string derivation_description;
  // The patient directions of the image's rows (left to right) and columns (top to bottom),
  // e.g. "L" and "F" for an anterior view; empty: unknown.
  std::string row_direction, column_direction;
  bool burned_in_annotation = false;  // patient identification drawn into the pixels
};

// What a rendering of `description` carries: the volume's patient and study (when it came from
// DICOM), the rendering summary as derivation, the view's row and column directions.
SecondaryCaptureInfo secondary_capture_info(const SceneDescription& description, const Volume* volume);

// Writes `image` to `path` (the file appears only when complete). Errors name the file.
Status write_secondary_capture(const std::string& path, const Rgb8Image& image, const SecondaryCaptureInfo& info);
// Writes straight into `file` (a temporary of write_atomically / write_together); messages name
// `path`.
Status write_secondary_capture_file(const std::string& file, const Rgb8Image& image, const SecondaryCaptureInfo& info,
                                    const std::string& path);

}  // namespace rvx
