#pragma once
// Writes small synthetic DICOM images with DCMTK for the tests: known geometry, known voxels.
#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rvx::test {

enum class Syntax { explicit_le, implicit_le, explicit_be, deflated, rle, jpeg_lossless, jpeg_ls_lossless, jpeg_baseline };

struct SliceSpec {
  std::string series_uid = "1.2.826.0.1.3680043.9.7777.1";
  std::string sop_uid;  // default: derived from series uid and instance
  std::string modality = "CT";
  std::string description = "test series";
  std::string frame_of_reference_uid = "1.2.826.0.1.3680043.9.7777.9";
  std::string patient_position;             // empty: tag omitted
  std::string image_type = "ORIGINAL\\PRIMARY\\AXIAL";
  int series_number = 1;
  int instance_number = 1;
  int rows = 6, columns = 5;
  glm::dvec3 position{0.0};               // ImagePositionPatient
  glm::dvec3 row_cosine{1, 0, 0}, column_cosine{0, 1, 0};
  double row_spacing = 0.8, column_spacing = 0.6;  // PixelSpacing[0], [1]
  double slice_thickness = 0.0;             // 0: tag omitted
  double slope = 1.0, intercept = 0.0;
  bool write_rescale = true;
  int bits_allocated = 16;                  // 8 or 16
  bool is_signed = true;
  std::vector<int> pixels;                  // rows*columns stored values, row by row
  Syntax syntax = Syntax::explicit_le;
  bool omit_position = false, omit_orientation = false, omit_pixels = false;
  int frames = 1;                           // >1: pixels holds all frames
  std::vector<double> grid_frame_offsets;   // RT dose style multi-frame positions
  std::vector<glm::dvec3> frame_positions;  // enhanced style per-frame positions
};

// Writes the file; throws std::runtime_error on failure (a broken test fixture).
void write_dicom(const std::string& path, const SliceSpec& spec);

// The voxel value a test series stores at (i, j) of slice s: distinct, signed, deterministic.
inline int test_pixel(int i, int j, int s) { return (i * 7 + j * 131 + s * 1031) % 3001 - 1000; }

}  // namespace rvx::test
