#pragma once
// The NIfTI-1 / NIfTI-2 header, parsed and checked before ITK or an allocation sees it. ITK's
// niftilib allocates whatever dims say, aborts inside vnl on a NaN in the sform, reads a file
// with a corrupt magic as Analyze (whose orientation differs: a left-right flip), and turns
// NaN/Inf voxels into 0; so the header is validated here and the voxels are read by
// io/volume_io itself. ITK only turns the checked qform/sform into LPS geometry.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "scene/result.h"

namespace rvx {

struct NiftiHeader {
  int version = 1;        // 1 (348-byte header) or 2 (540-byte header)
  bool swapped = false;   // written with the other byte order
  int ndim = 3;
  std::array<std::int64_t, 8> dim{};
  int datatype = 0, bitpix = 0;
  std::array<double, 8> pixdim{};
  std::uint64_t vox_offset = 0;
  double scl_slope = 0.0, scl_inter = 0.0;
  int qform_code = 0, sform_code = 0;
  std::uint64_t voxels = 0;      // product of dim[1..ndim]
  std::uint64_t data_bytes = 0;  // voxels * bitpix / 8
  // The voxels are scaled (scl_slope/scl_inter present and not the identity): read as float.
  bool scaled() const;
  int header_bytes() const { return version == 1 ? 348 : 540; }
};

// `bytes`: the start of the (decompressed) file, at least 540 bytes when the file has them.
// The message names the field and its value.
Result<NiftiHeader> parse_nifti_header(std::string_view bytes);

}  // namespace rvx
