#include "io/nifti_header.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace rvx {
namespace {

// Reads little- or big-endian fields of the header.
struct Fields {
  std::string_view b;
  bool swap;
  template <class T>
  T get(std::size_t off) const {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, b.data() + off, sizeof(T));
    if (swap) std::reverse(raw, raw + sizeof(T));
    T v;
    std::memcpy(&v, raw, sizeof(T));
    return v;
  }
};

std::string text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string printable(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '\0') break;
    out += (c >= 32 && c < 127) ? c : '?';
  }
  return out;
}

int bits_of(int datatype) {
  switch (datatype) {
    case 2: case 256: return 8;                       // uint8, int8
    case 4: case 512: return 16;                      // int16, uint16
    case 8: case 16: case 768: return 32;             // int32, float32, uint32
    case 64: case 1024: case 1280: return 64;         // float64, int64, uint64
    default: return 0;
  }
}

std::string non_scalar(int datatype) {
  switch (datatype) {
    case 128: return "RGB voxels (datatype 128)";
    case 2304: return "RGBA voxels (datatype 2304)";
    case 32: case 1792: case 2048: return "complex voxels (datatype " + std::to_string(datatype) + ")";
    case 1536: return "128-bit float voxels (datatype 1536)";
    default: return {};
  }
}

// Where NIfTI-1 and NIfTI-2 keep the fields read here: the same fields, in NIfTI-2 wider
// (64-bit dims and vox_offset, double reals, 32-bit codes) and at other byte offsets.
struct FieldOffsets {
  std::size_t datatype, bitpix, dim, pixdim, vox_offset, scl_slope, scl_inter, qform_code, sform_code, quatern, srow;
};
constexpr FieldOffsets kNifti1{70, 72, 40, 76, 108, 112, 116, 252, 254, 256, 280};
constexpr FieldOffsets kNifti2{12, 14, 16, 104, 168, 176, 184, 344, 348, 352, 400};

// quatern: b, c, d, then the offsets x, y, z.
template <class Dim, class Real, class VoxOffset, class Code>
void read_fields(const Fields& f, const FieldOffsets& at, NiftiHeader& h, double& vox_offset, double quatern[6],
                 double srow[3][4]) {
  h.datatype = f.get<std::int16_t>(at.datatype);
  h.bitpix = f.get<std::int16_t>(at.bitpix);
  for (std::size_t d = 0; d < 8; ++d) h.dim[d] = f.get<Dim>(at.dim + sizeof(Dim) * d);
  for (std::size_t d = 0; d < 8; ++d) h.pixdim[d] = f.get<Real>(at.pixdim + sizeof(Real) * d);
  vox_offset = double(f.get<VoxOffset>(at.vox_offset));
  h.scl_slope = f.get<Real>(at.scl_slope);
  h.scl_inter = f.get<Real>(at.scl_inter);
  h.qform_code = f.get<Code>(at.qform_code);
  h.sform_code = f.get<Code>(at.sform_code);
  for (std::size_t i = 0; i < 6; ++i) quatern[i] = f.get<Real>(at.quatern + sizeof(Real) * i);
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 4; ++c) srow[r][c] = f.get<Real>(at.srow + sizeof(Real) * (4 * r + c));
}

}  // namespace

bool NiftiHeader::scaled() const {
  return std::isfinite(scl_slope) && scl_slope != 0.0 && (scl_slope != 1.0 || scl_inter != 0.0);
}

Result<NiftiHeader> parse_nifti_header(std::string_view b) {
  if (b.size() < 348) return Error{"file is too short for a NIfTI header (" + std::to_string(b.size()) + " bytes)"};
  NiftiHeader h;
  std::int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, b.data(), 4);
  const std::int32_t swapped_size = std::int32_t(__builtin_bswap32(std::uint32_t(sizeof_hdr)));
  if (sizeof_hdr == 348 || swapped_size == 348) {
    h.version = 1;
    h.swapped = sizeof_hdr != 348;
  } else if (sizeof_hdr == 540 || swapped_size == 540) {
    h.version = 2;
    h.swapped = sizeof_hdr != 540;
    if (b.size() < 540) return Error{"file is too short for a NIfTI-2 header (" + std::to_string(b.size()) + " bytes)"};
  } else {
    return Error{"not a NIfTI file (sizeof_hdr is " + std::to_string(sizeof_hdr) + ", expected 348 or 540)"};
  }
  const Fields f{b, h.swapped};
  // The magic tells NIfTI from Analyze 7.5, whose orientation is ambiguous; a single .nii file
  // holds its voxels ("n+1"), a header-only "ni1" needs an .img beside it.
  const std::string_view magic = h.version == 1 ? b.substr(344, 4) : b.substr(4, 8);
  const bool single = h.version == 1 ? magic == std::string_view("n+1\0", 4)
                                     : magic == std::string_view("n+2\0\r\n\032\n", 8);
  if (!single) {
    const bool pair = h.version == 1 ? magic == std::string_view("ni1\0", 4) : magic.substr(0, 4) == std::string_view("ni2\0", 4);
    if (pair) return Error{"NIfTI header-only file (magic 'ni" + std::to_string(h.version) + "'): its voxels are in a separate .img file, which is not supported"};
    return Error{"not a NIfTI-" + std::to_string(h.version) + " file (magic '" + printable(magic) +
                 "'; an Analyze 7.5 or damaged header, whose orientation cannot be trusted)"};
  }
  double quatern[6], srow[3][4], vox_offset_f;
  if (h.version == 1)
    read_fields<std::int16_t, float, float, std::int16_t>(f, kNifti1, h, vox_offset_f, quatern, srow);
  else
    read_fields<std::int64_t, double, std::int64_t, std::int32_t>(f, kNifti2, h, vox_offset_f, quatern, srow);
  const auto [qb, qc, qd, qx, qy, qz] = quatern;
  h.ndim = int(h.dim[0]);
  if (h.dim[0] < 1 || h.dim[0] > 7)
    return Error{"inconsistent header: dim[0] = " + std::to_string(h.dim[0]) + " (must be 1..7)"};
  h.voxels = 1;
  for (int d = 1; d <= h.ndim; ++d) {
    const std::int64_t n = h.dim[std::size_t(d)];
    if (n < 1)
      return Error{"inconsistent header: dim[" + std::to_string(d) + "] = " + std::to_string(n) + " with dim[0] = " +
                   std::to_string(h.ndim)};
    if (n > (1 << 30) || h.voxels > (1ull << 40) / std::uint64_t(n))
      return Error{"header claims an absurd image size (dim[" + std::to_string(d) + "] = " + std::to_string(n) + ")"};
    h.voxels *= std::uint64_t(n);
  }
  for (int d = 4; d <= h.ndim; ++d)
    if (h.dim[std::size_t(d)] != 1)
      return Error{"4D images (time series) are not supported (dim[" + std::to_string(d) + "] = " +
                   std::to_string(h.dim[std::size_t(d)]) + ")"};
  if (auto why = non_scalar(h.datatype); !why.empty()) return Error{why + " are not a scalar volume"};
  const int bits = bits_of(h.datatype);
  if (bits == 0) return Error{"unsupported or invalid NIfTI datatype " + std::to_string(h.datatype)};
  if (h.bitpix != bits)
    return Error{"inconsistent header: bitpix " + std::to_string(h.bitpix) + " does not match datatype " +
                 std::to_string(h.datatype)};
  h.data_bytes = h.voxels * std::uint64_t(bits / 8);
  for (int d = 1; d <= std::min(h.ndim, 3); ++d) {
    const double p = h.pixdim[std::size_t(d)];
    if (!std::isfinite(p) || p == 0.0 || std::abs(p) > 1e6)
      return Error{"inconsistent header: pixdim[" + std::to_string(d) + "] = " + text(p) + " (a voxel size in mm)"};
  }
  if (!std::isfinite(vox_offset_f) || vox_offset_f < double(h.header_bytes()) || vox_offset_f > 1e15)
    return Error{"inconsistent header: vox_offset " + text(vox_offset_f)};
  h.vox_offset = std::uint64_t(vox_offset_f);
  if (h.scl_slope != 0.0 && std::isfinite(h.scl_slope) && !std::isfinite(h.scl_inter))
    return Error{"inconsistent header: scl_inter = " + text(h.scl_inter) + " with scl_slope " + text(h.scl_slope)};
  // Orientation: the qform and sform that ITK turns into the direction matrix must be finite and
  // describe a real (non-singular) frame; a NaN here aborts ITK.
  if (h.qform_code < 0 || h.qform_code > 5 || h.sform_code < 0 || h.sform_code > 5)
    return Error{"inconsistent header: qform_code " + std::to_string(h.qform_code) + ", sform_code " +
                 std::to_string(h.sform_code) + " (must be 0..5)"};
  for (const double v : {qb, qc, qd, qx, qy, qz, h.pixdim[0]})
    if (!std::isfinite(v) || std::abs(v) > 1e9)
      return Error{"invalid orientation: the qform (quatern_b/c/d, qoffset, qfac) holds " + text(v)};
  if (qb * qb + qc * qc + qd * qd > 1.0 + 1e-4)
    return Error{"invalid orientation: quaternion (" + text(qb) + ", " + text(qc) + ", " + text(qd) + ") is longer than 1"};
  if (h.sform_code > 0) {
    for (const auto& row : srow)
      for (double v : row)
        if (!std::isfinite(v) || std::abs(v) > 1e9) return Error{"invalid orientation: the sform (srow_x/y/z) holds " + text(v)};
    const double det = srow[0][0] * (srow[1][1] * srow[2][2] - srow[1][2] * srow[2][1]) -
                       srow[0][1] * (srow[1][0] * srow[2][2] - srow[1][2] * srow[2][0]) +
                       srow[0][2] * (srow[1][0] * srow[2][1] - srow[1][1] * srow[2][0]);
    if (!(std::abs(det) > 1e-12)) return Error{"invalid orientation: the sform's 3x3 part is singular"};
  }
  return h;
}

}  // namespace rvx
