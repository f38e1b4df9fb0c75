#pragma once
// Strict readers of the four mesh formats over a file's bytes. OpenMesh's readers crash or loop
// on malformed PLY headers, allocate whatever an OFF face count says, and drop faces without a
// word (out-of-range indices, OFF faces carrying colours, NaN coordinates), so meshes are parsed
// here: every count is checked against the bytes left before anything is reserved, every index
// against the vertex count, every coordinate for finiteness, and every loop consumes input.
//   OFF  ASCII and binary, with the ST/C/N/4/n prefixes (COFF, NOFF, 4OFF, ...) and per-face
//        colours; '#' comments anywhere.
//   PLY  ascii, binary_little_endian, binary_big_endian; any extra elements and properties.
//   OBJ  v and f (v, v/vt, v//vn, v/vt/vn, negative references); other statements ignored,
//        free-form geometry (curv, surf) refused.
//   STL  binary (by its exact size) and ASCII; identical vertices are merged.
// Polygons are triangulated (io/polygon_triangulation.h). Messages name the element and the
// problem, never the file: the caller adds the path.
#include <string>
#include <string_view>

#include "scene/mesh.h"
#include "scene/result.h"

namespace rvx {

// ext: "off", "obj", "stl" or "ply" (lower case).
Result<TriangleMesh> parse_mesh(std::string_view bytes, const std::string& ext);

}  // namespace rvx
