#pragma once
// Triangle meshes from OFF, OBJ, STL (ASCII and binary) and PLY, read by our own strict parsers
// (io/mesh_parsers.h says why) and written through OpenMesh; polygons are triangulated.
// Coordinates are taken as patient LPS mm unless a placement transform is set.
#include <string>

#include "scene/mesh.h"
#include "scene/result.h"

namespace rvx {

Result<TriangleMesh> read_mesh_file(const std::string& path);
Status write_mesh_file(const std::string& path, const TriangleMesh& mesh);

// A placement (mesh frame -> LPS mm) from either
//   "t=x,y,z;r=rx,ry,rz;s=k"  (any subset, any order; s may be "kx,ky,kz"), meaning
//                             M = T(t) * Rz(rz) * Ry(ry) * Rx(rx) * S(s), angles in degrees:
//                             scale first, rotate about x, then y, then z, then translate;
//   or the path of a text file with a 4x4 matrix, 16 numbers row by row (last row 0 0 0 1).
Result<glm::dmat4> parse_mesh_transform(const std::string& spec);
// The same, as the parts a user edits: t/r/s for the first form, `base` for a matrix file.
Result<MeshPlacement> parse_mesh_placement(const std::string& spec);

}  // namespace rvx
