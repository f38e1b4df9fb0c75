#pragma once
// The MetaImage (.mha/.mhd) header, parsed and checked before ITK sees the file. ITK's MetaIO
// accepts a truncated data section with zeros, prints its complaints on stderr and reports a
// missing .raw as the header's error, so sizes, types and the data file are checked here and the
// voxels are read by io/volume_io itself; ITK only turns the checked header into geometry.
#include <cstdint>
#include <string>
#include <string_view>

#include "scene/result.h"

namespace rvx {

enum class MetaElement { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64 };

struct MetaImageHeader {
  int ndims = 0;
  std::int64_t dims[4] = {1, 1, 1, 1};
  MetaElement element = MetaElement::u8;
  int element_bytes = 1;
  bool big_endian = false;
  bool compressed = false;
  std::int64_t compressed_size = -1;  // CompressedDataSize, -1 when absent
  std::int64_t header_size = 0;       // HeaderSize of an external data file (-1: data at its end)
  std::string data_file;              // "LOCAL" or the data file's path (resolved beside the header)
  std::uint64_t data_offset = 0;      // LOCAL: where the voxels start in the .mha
  std::uint64_t voxels = 0, data_bytes = 0;
};

// `text`: the start of the file (the header must end within it); `path`: the header's path, to
// resolve the data file. Messages name the field and the problem (the caller adds the path).
Result<MetaImageHeader> parse_metaimage_header(std::string_view text, const std::string& path);

}  // namespace rvx
