#include "io/jpeg2000_frames.h"

#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmTrace.h>

#include <mutex>

namespace rvx {

Result<std::vector<char>> decode_jpeg2000_frames(const std::string& path, std::size_t expected_bytes) {
  static std::once_flag quiet;
  std::call_once(quiet, [] {
    // Problems come back through our message, not GDCM's stderr.
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetDebug(false);
    gdcm::Trace::SetError(false);
  });
  gdcm::ImageReader reader;
  reader.SetFileName(path.c_str());
  if (!reader.Read()) return Error{"cannot decode the JPEG 2000 pixel data (GDCM cannot read the file)"};
  const gdcm::Image& image = reader.GetImage();
  const std::size_t length = image.GetBufferLength();
  if (length != expected_bytes)
    return Error{"JPEG 2000 pixel data decode to " + std::to_string(length) + " bytes, the header describes " +
                 std::to_string(expected_bytes)};
  std::vector<char> buffer(length);
  if (!image.GetBuffer(buffer.data())) return Error{"cannot decode the JPEG 2000 pixel data (corrupt codestream)"};
  return buffer;
}

}  // namespace rvx
