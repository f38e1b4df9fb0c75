#pragma once
// The outer head surface of an MRI (e.g. Colin27's ch2.nii.gz) as a triangle mesh, decimated to a
// face count, for the seed paper's experiment. Extraction: threshold, keep the largest connected
// component, fill its internal holes (so ventricles and sinuses leave no inner surfaces), pad by a
// voxel (a closed surface even where the head touches the image border), then ITK's
// BinaryMask3DMeshSource. Decimation: OpenMesh's Decimater with the quadric error module; counts
// above the extracted surface's are reached by decimating to a quarter and splitting every face
// in four at its edge midpoints.
// Generated meshes are cached (see head_mesh_cache_dir), since extraction and decimation take
// seconds to tens of seconds.
#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/result.h"

namespace rvx {

struct HeadMeshParams {
  double threshold = 0.0;  // voxel value above which is head; <= 0: 25% of the 99th percentile
};

// Full-resolution outer surface of `mri_path`, in patient LPS mm.
Result<TriangleMesh> extract_head_surface(const std::string& mri_path, const HeadMeshParams& params);

// Every face split in four at its edge midpoints (shared edges share their midpoint).
TriangleMesh split_at_edge_midpoints(const TriangleMesh& mesh);

// `mesh` decimated (or decimated, then split) to `target_faces` faces. Quadric decimation
// removes two faces per collapse, so the count can end one off the target.
Result<TriangleMesh> resample_mesh_faces(const TriangleMesh& mesh, std::size_t target_faces);

// The head surface of `mri_path` at each of `face_counts`, from the cache when present. Each
// mesh is keyed by the input file (path, size, modification time), the parameters and the count.
Result<std::vector<TriangleMesh>> cached_head_meshes(const std::string& mri_path,
                                                     const HeadMeshParams& params,
                                                     const std::vector<std::size_t>& face_counts,
                                                     std::string* log = nullptr);

// The cache file format: written atomically with a CRC-32; read_mesh_cache is false (and the
// mesh is rebuilt) for a missing, truncated, corrupted or foreign file.
Status write_mesh_cache(const std::string& path, const TriangleMesh& mesh);
bool read_mesh_cache(const std::string& path, TriangleMesh& mesh);

// $RVX_CACHE_DIR, else $XDG_CACHE_HOME/rendervox, else ~/.cache/rendervox.
std::string head_mesh_cache_dir();

}  // namespace rvx
