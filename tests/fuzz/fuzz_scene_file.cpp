// Scene files (JSON, docs/scene_file.md). A file that parses must also survive its own round
// trip: written back and read again it gives the same text (a scene the application saves must
// open again as the same scene).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string folder = "/fuzz/scenes";
  auto scene = rvx::parse_scene_json(text, "fuzz.rvxscene", folder);
  if (!scene) return 0;
  const std::string written = rvx::scene_json(*scene, folder);
  auto again = rvx::parse_scene_json(written, "fuzz.rvxscene (written back)", folder);
  if (!again || rvx::scene_json(*again, folder) != written) std::abort();
  return 0;
}
