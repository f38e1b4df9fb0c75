#pragma once
// The embedded demo: a CT-like head phantom (scalp, skull shell, brain, a denser tumour) in HU,
// and a cylindrical instrument aimed at the tumour. Generated in code so it needs no download.
#include "scene/scene.h"

namespace rvx {

struct DemoSceneInfo {
  glm::dvec3 tumour_center_mm;
  double tumour_radius_mm;
};

Scene make_demo_scene(DemoSceneInfo* info = nullptr);
// The demo's meshes alone (the instrument), as make_demo_scene places them; cheap.
std::vector<TriangleMesh> make_demo_meshes();
// The demo's classification table (in HU).
TransferFunction make_demo_transfer_function();

}  // namespace rvx
