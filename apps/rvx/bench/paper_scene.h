#pragma once
// The seed paper's kind of scene on real data: an MR brain (Colin27, mricron-data) with a
// translucent outer head surface around it. The head surface is the outer surface of the head MRI
// extracted and decimated by bench/head_mesh (cached after the first run).
//
// Two forms: load_paper_scene() gives one scene at the paper's largest face count (for studies
// such as `rvx chart`); the bench's parts (`rvx bench paper` and its Google Benchmark) give the
// brain cropped to its non-zero box, the head at every face count, and the bench's table and
// camera.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "scene/camera.h"
#include "scene/result.h"
#include "scene/scene.h"

namespace rvx {

inline constexpr const char* kColinBrain = "/usr/share/mricron/templates/ch2bet.nii.gz";
inline constexpr const char* kColinHead = "/usr/share/mricron/templates/ch2.nii.gz";
inline constexpr std::size_t kPaperHeadFaces = 9184;
// The head's face counts of the paper's Tables 1-2, and the bench's sizes beyond them.
inline constexpr std::array<std::size_t, 3> kPaperFaceCounts = {564, 2296, kPaperHeadFaces};
inline constexpr std::array<std::size_t, 3> kBeyondPaperFaceCounts = {36000, 150000, 1000000};

Result<Scene> load_paper_scene(const std::string& brain_path = kColinBrain,
                               const std::string& head_path = kColinHead);

// The smallest box holding every non-zero voxel (the whole volume when all are zero).
Volume crop_to_nonzero(const Volume& volume);
// The cropped brain with `head` as a translucent surface and the bench's T1 table.
Scene paper_bench_scene(const Volume& brain, const TriangleMesh& head);
// 360x360, zoomed so a frame of `scene` casts about the paper's implied 113,616 rays.
Camera paper_bench_camera(const Scene& scene);

// What `rvx bench paper` renders: ch2bet cropped to its non-zero box, and the outer surface of ch2
// at each face count.
struct PaperBenchData {
  std::string brain_path, head_path;
  Volume brain;
  std::vector<std::size_t> face_counts;  // of `heads`, in order
  std::vector<TriangleMesh> heads;
  std::string mesh_cache_dir;            // where the head meshes are cached
  std::string mesh_log;                  // what the mesh cache did (found, made)
  double load_ms = 0.0;                  // reading, cropping and the meshes
};

// `data_dir` holds ch2bet.nii.gz and ch2.nii.gz.
Result<PaperBenchData> load_paper_bench_data(const std::string& data_dir,
                                             const std::vector<std::size_t>& face_counts);

}  // namespace rvx
