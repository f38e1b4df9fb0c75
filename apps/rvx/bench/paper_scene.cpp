#include "bench/paper_scene.h"

#include <algorithm>
#include <cmath>

#include "bench/head_mesh.h"
#include "bench/surface_pass.h"
#include "io/volume_io.h"
#include "render/timing.h"

namespace rvx {

Result<Scene> load_paper_scene(const std::string& brain_path, const std::string& head_path) {
  auto brain = read_volume_file(brain_path);
  if (!brain) return Error{brain.error()};

  Scene scene;
  const auto [lo, hi] = brain->value_range();
  scene.transfer_function = *preset_transfer_function("mr-brain", lo, hi);
  scene.volume = std::move(brain.value());

  // The outer head surface at the paper's largest face count, from the mesh cache when present.
  auto heads = cached_head_meshes(head_path, HeadMeshParams{}, {kPaperHeadFaces});
  if (!heads) return Error{heads.error()};
  TriangleMesh skin = std::move(heads->front());
  skin.name = "head surface";
  skin.rgba = {0.93f, 0.75f, 0.65f, 0.2f};
  scene.meshes.push_back(std::move(skin));
  if (auto why = scene.validate(); !why.empty()) return Error{brain_path + ": " + why};
  return scene;
}

Volume crop_to_nonzero(const Volume& v) {
  const auto& g = v.geometry;
  glm::ivec3 lo = g.dims, hi(-1);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        if (v.value(i, j, k) != 0.0) {
          lo = glm::min(lo, glm::ivec3(i, j, k));
          hi = glm::max(hi, glm::ivec3(i, j, k));
        }
  if (hi.x < 0) return v;
  Volume out;
  out.modality = v.modality;
  out.geometry = g;
  out.geometry.dims = hi - lo + 1;
  out.geometry.origin_mm = g.index_to_world(glm::dvec3(lo));
  std::visit(
      [&](const auto& src) {
        using T = typename std::decay_t<decltype(src)>::value_type;
        std::vector<T> dst(out.geometry.voxel_count());
        for (int k = 0; k < out.geometry.dims.z; ++k)
          for (int j = 0; j < out.geometry.dims.y; ++j)
            for (int i = 0; i < out.geometry.dims.x; ++i)
              dst[out.geometry.linear_index(i, j, k)] = src[g.linear_index(i + lo.x, j + lo.y, k + lo.z)];
        out.voxels = std::move(dst);
      },
      v.voxels);
  return out;
}

Scene paper_bench_scene(const Volume& brain, const TriangleMesh& head) {
  Scene s;
  s.volume = brain;
  // T1 brain: grey matter faint, white matter dense; opacity per mm.
  s.transfer_function.opacity_unit_distance_mm = 1.0;
  s.transfer_function.points = {{0.0, {0, 0, 0, 0}},          {30.0, {0.8f, 0.55f, 0.45f, 0.0f}},
                                {60.0, {0.85f, 0.6f, 0.5f, 0.05f}}, {90.0, {0.95f, 0.85f, 0.75f, 0.3f}},
                                {120.0, {1, 0.97f, 0.9f, 0.6f}},     {255.0, {1, 1, 1, 0.8f}}};
  TriangleMesh m = head;
  m.rgba = {0.95f, 0.78f, 0.65f, 0.3f};
  s.meshes.push_back(std::move(m));
  return s;
}

Camera paper_bench_camera(const Scene& scene) {
  Camera cam;
  cam.width = cam.height = 360;
  // Zoom so the frame casts about as many rays as the paper's (its brute-force count / faces).
  const double paper_rays = 1043449344.0 / 9184.0;
  for (int i = 0; i < 4; ++i) {
    const double n = double(frame_rays(scene, cam, 1 << 30).total_rays);
    cam.zoom *= std::sqrt(paper_rays / std::max(n, 1.0)) * (i == 3 ? 0.999 : 1.0);
  }
  return cam;
}

Result<PaperBenchData> load_paper_bench_data(const std::string& data_dir,
                                             const std::vector<std::size_t>& face_counts) {
  const auto start = Clock::now();
  PaperBenchData d;
  d.brain_path = data_dir + "/ch2bet.nii.gz";
  d.head_path = data_dir + "/ch2.nii.gz";
  auto brain = read_volume_file(d.brain_path);
  if (!brain) return Error{brain.error()};
  d.brain = crop_to_nonzero(*brain);
  auto heads = cached_head_meshes(d.head_path, {}, face_counts, &d.mesh_log);
  if (!heads) return Error{heads.error()};
  d.heads = std::move(heads.value());
  d.face_counts = face_counts;
  d.load_ms = ms_since(start);
  d.mesh_cache_dir = head_mesh_cache_dir();
  return d;
}

}  // namespace rvx
