#pragma once
// DICOM series assembly: scan a folder (recursively) or one file, group the images into stacks,
// check the geometry, and build a Volume in patient LPS mm. DCMTK stays inside the .cpp.
//
// Grouping: by SeriesInstanceUID, then within a series by orientation (ImageOrientationPatient),
// image size and pixel spacing. A series that splits into several stacks lists them as
// "UID#1", "UID#2", ...; localizer/scout images (ImageType contains LOCALIZER) form their own
// stack, are listed and never loaded as a volume.
//
// Geometry: slices are sorted by ImagePositionPatient · normal (normal = row × column cosines);
// the slice spacing comes from the positions (never SliceThickness); direction columns are the
// row cosine, the column cosine and the normal, so oblique stacks keep their orientation.
//
// What is detected and what is done (never a silently wrong volume):
//   duplicate positions        refused (copies of one SOP instance with identical pixels are
//                              dropped, noted; the same SOP instance with different pixels is
//                              refused, naming both files)
//   missing slices             refused (every gap a whole multiple of the smallest, some 2x or
//                              more), naming the first gap
//   variable slice spacing     resampled (linear along the normal, as dcm2niix and 3D Slicer do)
//                              onto an equidistant grid whose spacing is the smallest gap (no
//                              detail along the normal is lost anywhere), at most 4x the slice
//                              count; noted with the range of gaps. Refused instead with
//                              DicomOptions::strict_spacing. Positions within 0.1 slice of a
//                              regular grid (few decimals) count as regular, noted.
//   gantry/detector tilt       loaded up to 45 deg: each slice is shifted in-plane (bilinear)
//                              onto a grid whose third axis is the normal; the grid grows to keep
//                              all data; integer voxels are rounded. Noted with the tilt angle.
//                              A larger in-plane drift is not a tilt: refused.
//   Siemens mosaics            (ImageType MOSAIC) cut into their tiles: NumberOfImagesInMosaic
//                              and SliceNormalVector from the CSA header, the tile grid from the
//                              image size, the first slice's position corrected from the mosaic's
//                              corner to the tile's (as dcm2niix and nibabel do), the spacing from
//                              SpacingBetweenSlices or SliceThickness; refused, naming the
//                              mosaic, when the CSA header is missing or incomplete
//   JPEG 2000                  decoded through GDCM (OpenJPEG), lossless voxel-exact
//   implausible geometry       PixelSpacing outside 0.001..1000 mm, positions beyond 1e6 mm,
//                              unreadable or zero RescaleSlope, rescaled values beyond 1e30:
//                              the file is skipped with the reason
//   positions not on a line    refused
//   mixed sizes/orientations   separate stacks ("UID#n"), each loadable on its own
//   localizer images           own stack, refused as a volume, noted
//   multi-frame files          loaded when each frame has a position (enhanced CT/MR per-frame
//                              functional groups, or GridFrameOffsetVector as in RT dose);
//                              otherwise refused
//   unreadable files           listed as skipped; a series that lost a file is refused, naming
//                              the file and why (e.g. truncated)
// Voxels: stored values × RescaleSlope + RescaleIntercept (CT in HU). When every slope and
// intercept is integral the volume stays integer (int16 for CT, uint8/uint16 when the values
// fit), otherwise float. Slices are decoded straight into the final voxel buffer.
#include <glm/glm.hpp>

#include <string>
#include <vector>

#include "io/load_control.h"
#include "scene/patient_study.h"
#include "scene/result.h"
#include "scene/volume.h"

namespace rvx {

// One image plane of a stack: a single-frame file or one frame of a multi-frame file.
struct DicomSlice {
  std::string file;
  int frame = 0;
  int tile = -1;                // Siemens mosaic: the tile of the frame this slice is cut from
  glm::dvec3 position_mm{0.0};  // ImagePositionPatient of the first pixel, LPS
  double slope = 1.0, intercept = 0.0;
  int instance_number = 0;
};

struct DicomStack {
  std::string id;          // what --series accepts: the UID, or "UID#n" when the series splits
  std::string series_uid;
  std::string modality, description;
  std::string frame_of_reference_uid, patient_position;
  int series_number = 0;
  PatientStudy patient_study;  // of the stack's first file; the loaded volume carries it
  bool localizer = false;
  std::size_t file_count = 0;
  std::vector<DicomSlice> slices;  // sorted along the normal once the stack is checked
  // Pixel format shared by the stack.
  int rows = 0, columns = 0;
  int bits_allocated = 0, bits_stored = 0, high_bit = 0, pixel_representation = 0;
  glm::dvec3 row_cosine{1, 0, 0}, column_cosine{0, 1, 0};
  double row_spacing_mm = 1.0, column_spacing_mm = 1.0;  // PixelSpacing: between rows, columns
  double slice_thickness_mm = 0.0;
  double gantry_tilt_tag_deg = 0.0;

  // Filled by the geometry check. For a tilted stack the geometry is that of the resampled grid.
  VolumeGeometry geometry;
  double tilt_deg = 0.0;
  glm::dvec2 tilt_shift_px_per_slice{0.0};  // in-plane shift (columns, rows) from slice k to k+1
  glm::dvec2 tilt_shift_px_per_mm{0.0};     // the same per mm along the normal
  glm::dvec2 tilt_origin_px{0.0};           // first slice's offset in the resampled grid
  // Variable spacing: the output slices are interpolated along the normal between the input
  // slices at `slice_z_mm` (from the first); otherwise output slice k is input slice k.
  bool resampled = false;
  std::vector<double> slice_z_mm;
  // Siemens mosaic: the stored image (mosaic_columns x mosaic_rows) holds tiles of columns x rows.
  int mosaic_columns = 0, mosaic_rows = 0;
  bool jpeg2000 = false;  // pixel data decoded by GDCM
  std::vector<std::string> notes;  // conditions found and handled
  std::string problem;             // non-empty: cannot be loaded as a volume, and why
  bool loadable() const { return problem.empty(); }
};

struct DicomSkippedFile {
  std::string file;
  std::string reason;
};

struct DicomScan {
  std::string root;
  std::vector<DicomStack> stacks;
  std::vector<DicomSkippedFile> skipped;  // not DICOM, not an image, unreadable
};

struct DicomOptions {
  // Refuse variable slice spacing instead of resampling it.
  bool strict_spacing = false;
};

// Scans a folder recursively, or a single file. Errors only for a path that does not exist or
// a cancelled scan; bad files are listed in `skipped` and bad stacks carry a `problem`.
Result<DicomScan> scan_dicom(const std::string& path, const LoadControl* control = nullptr,
                             const DicomOptions& options = {});

// The stack `id` names (a stack id, or a SeriesInstanceUID with one volume stack); with an
// empty id the only stack that is not a localizer. The message lists the choices otherwise.
Result<const DicomStack*> select_dicom_stack(const DicomScan& scan, const std::string& id);

Result<Volume> load_dicom_stack(const DicomStack& stack, const LoadControl* control = nullptr);

// One image of the stack (index into `slices`) as a one-slice volume, decoded and rescaled like
// the whole stack: a series browser's thumbnail without loading the series.
Result<Volume> load_dicom_slice(const DicomStack& stack, std::size_t index);

// scan + select + load.
Result<Volume> read_dicom_volume(const std::string& path, const std::string& series_id = {},
                                 const LoadControl* control = nullptr, const DicomOptions& options = {});

// True if the file starts with the DICOM preamble ("DICM" at byte 128) or DCMTK can parse it.
bool is_dicom_file(const std::string& path);
// The file's Modality ("CT", "RTPLAN", "RTSTRUCT", ...); empty when it is not DICOM or has none.
std::string dicom_modality(const std::string& path);

}  // namespace rvx
