#pragma once
// JPEG 2000 pixel data (transfer syntaxes 1.2.840.10008.1.2.4.90 lossless and .91 lossy), which
// DCMTK cannot decode without a commercial codec, decoded by GDCM (OpenJPEG inside). GDCM stays in
// the .cpp.
#include <cstddef>
#include <string>
#include <vector>

#include "scene/result.h"

namespace rvx {

// Every frame of the file's pixel data, decoded, in stored order: `expected_bytes` (rows x
// columns x frames x bytes per sample) must match what the codestream holds.
Result<std::vector<char>> decode_jpeg2000_frames(const std::string& path, std::size_t expected_bytes);

}  // namespace rvx
