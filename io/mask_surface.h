#pragma once
// Binary masks as closed triangle surfaces, and mesh decimation: ITK's BinaryMask3DMeshSource
// (marching cubes on the mask) and OpenMesh's quadric decimater. Shared by the RT Structure Set
// surfaces and the bench's head-surface extraction.
#include <cstdint>
#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/result.h"
#include "scene/volume.h"

namespace rvx {

struct MaskSurfaceOptions {
  // Laplacian smoothing passes on the surface (the voxel staircase shows less); 0: none.
  int smoothing_iterations = 0;
  // Decimated to at most this many faces; 0: as extracted.
  std::size_t max_faces = 0;
};

// The boundary of the voxels of `inside` (non-zero, x fastest, on `grid`) as a closed surface in
// LPS mm, faces oriented outward. The mask is padded by a voxel, so it closes at the border.
// Fails when the mask is empty or does not match the grid.
Result<TriangleMesh> mask_surface(const VolumeGeometry& grid, const std::vector<std::uint8_t>& inside,
                                  const std::string& name, const MaskSurfaceOptions& options = {});

// `mesh` decimated to `target_faces` faces (quadric error, no collapse that flips a face's
// normal by more than 60 degrees); meshes at or below the target are returned as they are.
// Quadric decimation removes two faces per collapse, so the count can end one off the target.
Result<TriangleMesh> decimate_mesh(const TriangleMesh& mesh, std::size_t target_faces);

}  // namespace rvx
