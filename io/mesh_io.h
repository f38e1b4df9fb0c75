#pragma once
// Triangle meshes from OFF, OBJ, STL (ASCII and binary) and PLY through OpenMesh; polygons are
// triangulated. Coordinates are taken as patient LPS mm unless a placement transform is set.
#include <string>

#include "scene/mesh.h"
#include "scene/result.h"

namespace rvx {

Result<TriangleMesh> read_mesh_file(const std::string& path);
Status write_mesh_file(const std::string& path, const TriangleMesh& mesh);

}  // namespace rvx
