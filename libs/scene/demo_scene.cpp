#include "scene/demo_scene.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace rvx {
namespace {

// Normalised ellipsoid radius: 1 on the surface.
double ellipsoid_radius(const glm::dvec3& p, const glm::dvec3& semi_axes) {
  return glm::length(p / semi_axes);
}

// 0 inside, 1 outside, linear over `width` (in units of the normalised radius) around 1:
// partial-volume edges like a real scanner's instead of a voxel staircase.
double outside_fraction(double r, double width) {
  return std::clamp((r - 1.0) / width + 0.5, 0.0, 1.0);
}

const glm::dvec3 kDemoTumourCenter(18.0, 10.0, 28.0);

}  // namespace

std::vector<TriangleMesh> make_demo_meshes() {
  const glm::dvec3 tumour_center = kDemoTumourCenter;
  // An instrument entering from anterior-superior-left, its tip at the tumour centre.
  TriangleMesh tool = make_cylinder(2.5, 150.0, 24);
  tool.name = "instrument";
  tool.rgba = {0.3f, 0.8f, 1.0f, 0.6f};
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.35, -0.75, 0.55));
  const glm::dvec3 tool_center = tumour_center + axis * 75.0;
  const glm::dvec3 z(0, 0, 1);
  const double angle = std::acos(std::clamp(glm::dot(z, axis), -1.0, 1.0));
  const glm::dvec3 rot_axis = glm::normalize(glm::cross(z, axis));
  tool.transform = glm::translate(glm::dmat4(1.0), tool_center) *
                   glm::rotate(glm::dmat4(1.0), angle, rot_axis);
  return {std::move(tool)};
}

TransferFunction make_demo_transfer_function() {
  TransferFunction tf;
  // Scalp faint, brain barely visible, tumour red, bone translucent white.
  tf.opacity_unit_distance_mm = 1.0;
  tf.points = {
      {-1000.0, {0.f, 0.f, 0.f, 0.f}},        {-400.0, {0.9f, 0.65f, 0.55f, 0.f}},
      {0.0, {0.9f, 0.7f, 0.6f, 0.002f}},       {30.0, {0.85f, 0.8f, 0.75f, 0.004f}},
      {60.0, {0.95f, 0.7f, 0.6f, 0.01f}},     {90.0, {0.95f, 0.5f, 0.4f, 0.0f}},
      {125.0, {1.f, 0.15f, 0.1f, 0.1f}},       {155.0, {1.f, 0.15f, 0.1f, 0.1f}},
      {190.0, {1.f, 0.3f, 0.2f, 0.0f}},        {400.0, {0.95f, 0.9f, 0.8f, 0.0f}},
      {1000.0, {1.f, 1.f, 0.96f, 0.08f}},
  };
  return tf;
}

Scene make_demo_scene(DemoSceneInfo* info) {
  Scene scene;
  Volume vol;
  vol.modality = "CT";
  auto& g = vol.geometry;
  g.dims = {112, 128, 112};
  g.spacing_mm = {1.6, 1.6, 2.0};
  g.origin_mm = -0.5 * (glm::dvec3(g.dims) - 1.0) * g.spacing_mm;  // centred on the LPS origin
  std::vector<std::int16_t> voxels(g.voxel_count());

  const glm::dvec3 head(76.0, 92.0, 104.0);
  const double skull_outer = 0.93, skull_inner = 0.86;
  const glm::dvec3 tumour_center = kDemoTumourCenter;
  const double tumour_radius = 13.0;
  const glm::dvec3 ventricle_center(0.0, 5.0, 10.0), ventricle_axes(9.0, 24.0, 12.0);

  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const glm::dvec3 p = g.index_to_world({double(i), double(j), double(k)});
        const double r = ellipsoid_radius(p, head);
        const double edge = 0.035;  // about two voxels
        // Layers from outside in: air, scalp (60 HU), skull (1000), brain (25), ventricles (5).
        double hu = -1000.0 + (60.0 + 1000.0) * (1.0 - outside_fraction(r, edge));
        const double in_skull = 1.0 - outside_fraction(r / skull_outer, edge);
        hu += (1000.0 - 60.0) * in_skull;
        const double in_brain = 1.0 - outside_fraction(r / skull_inner, edge);
        hu += (25.0 - 1000.0) * in_brain;
        const double in_ventricle =
            1.0 - outside_fraction(ellipsoid_radius(p - ventricle_center, ventricle_axes), 0.12);
        hu += (5.0 - 25.0) * in_ventricle;
        const double in_tumour =
            1.0 - outside_fraction(glm::length(p - tumour_center) / tumour_radius, 0.12);
        hu += (140.0 - 25.0) * in_tumour;
        voxels[g.linear_index(i, j, k)] = std::int16_t(std::lround(hu));
      }
  vol.voxels = std::move(voxels);
  scene.volume = std::move(vol);

  scene.transfer_function = make_demo_transfer_function();
  scene.meshes = make_demo_meshes();

  if (info) *info = {tumour_center, tumour_radius};
  return scene;
}

}  // namespace rvx
