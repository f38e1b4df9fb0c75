// Mesh readers: the first byte picks the format (OFF, OBJ, STL, PLY), the rest is the file.
#include <cstdint>
#include <string_view>

#include "io/mesh_parsers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExt[4] = {"off", "obj", "stl", "ply"};
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  auto mesh = rvx::parse_mesh(bytes, kExt[data[0] % 4]);
  if (mesh.ok()) (void)mesh->validate();
  return 0;
}
