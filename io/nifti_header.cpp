#include "io/nifti_header.h"

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace rvx {
namespace {

constexpr std::uint64_t kMaxBytes = 16ull << 30;  // 16 GiB: far beyond any scanner's volume

std::uint16_t swap16(std::uint16_t v) { return std::uint16_t((v >> 8) | (v << 8)); }
std::uint32_t swap32(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

int bytes_per_voxel(int datatype) {
  switch (datatype) {
    case 2: case 256: return 1;                 // uint8, int8
    case 4: case 512: return 2;                 // int16, uint16
    case 8: case 16: case 768: return 4;        // int32, float32, uint32
    case 64: case 1024: case 1280: case 32: return 8;  // float64, int64, uint64, complex64
    case 128: return 3;                         // RGB24
    case 2304: return 4;                        // RGBA32
    default: return 0;
  }
}

}  // namespace

std::string check_nifti_header(const std::string& path) {
  unsigned char h[348];
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return "cannot open file";
  const int got = gzread(f, h, sizeof h);
  gzclose(f);
  if (got < 4) return "file is too short to be NIfTI";
  std::uint32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, h, 4);
  bool swapped = false;
  if (sizeof_hdr != 348) {
    if (swap32(sizeof_hdr) == 348) swapped = true;
    else return {};  // NIfTI-2 or something else: ITK decides
  }
  if (got < 348) return "NIfTI header is truncated (" + std::to_string(got) + " of 348 bytes)";
  auto i16 = [&](int off) {
    std::uint16_t v;
    std::memcpy(&v, h + off, 2);
    return std::int16_t(swapped ? swap16(v) : v);
  };
  auto f32 = [&](int off) {
    std::uint32_t v;
    std::memcpy(&v, h + off, 4);
    if (swapped) v = swap32(v);
    float x;
    std::memcpy(&x, &v, 4);
    return x;
  };
  std::ostringstream why;
  const int ndim = i16(40);
  if (ndim < 1 || ndim > 7) {
    why << "NIfTI header has an invalid number of dimensions (" << ndim << ")";
    return why.str();
  }
  std::uint64_t voxels = 1;
  for (int d = 1; d <= ndim; ++d) {
    const int n = i16(40 + 2 * d);
    if (n <= 0) {
      why << "NIfTI header gives axis " << d << " a size of " << n << " (zero-size volume)";
      return why.str();
    }
    voxels *= std::uint64_t(n);
  }
  const int datatype = i16(70), bitpix = i16(72);
  const int bpv = bytes_per_voxel(datatype);
  if (bpv == 0) {
    why << "NIfTI header has an unknown datatype code " << datatype;
    return why.str();
  }
  if (bitpix != 8 * bpv) {
    why << "NIfTI header is inconsistent: datatype " << datatype << " needs " << 8 * bpv
        << " bits per voxel, bitpix says " << bitpix;
    return why.str();
  }
  const std::uint64_t bytes = voxels * std::uint64_t(bpv);
  if (bytes > kMaxBytes) {
    why << "NIfTI header claims an absurd size (" << (bytes >> 20) << " MiB of voxels)";
    return why.str();
  }
  const bool single_file = std::memcmp(h + 344, "n+1", 4) == 0;
  const float vox_offset = f32(108);
  if (single_file && (vox_offset < 348.f || !(vox_offset == vox_offset))) return "NIfTI header has an invalid vox_offset";
  const bool compressed = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  if (single_file && !compressed) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size < std::uint64_t(vox_offset) + bytes) {
      why << "file is truncated: header needs " << std::uint64_t(vox_offset) + bytes
          << " bytes, file has " << size;
      return why.str();
    }
  }
  return {};
}

}  // namespace rvx
