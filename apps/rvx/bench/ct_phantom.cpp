#include "bench/ct_phantom.h"
#include "scene/huge_pages.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace rvx {
namespace {

// Signed distance (mm, negative inside) to an ellipsoid's surface, to first order: the implicit
// function over its gradient's length. Exact on a sphere, within a few percent of the layer
// thicknesses here.
double ellipsoid_distance(const glm::dvec3& p, const glm::dvec3& semi_axes) {
  const glm::dvec3 q = p / semi_axes;
  const double r = glm::length(q);
  if (r < 1e-9) return -std::min({semi_axes.x, semi_axes.y, semi_axes.z});
  const double grad = glm::length(q / semi_axes) / r;
  return (r - 1.0) / grad;
}

// Fraction inside a boundary at signed distance d (mm), blurred over `width` mm: the partial
// volume of a scanner's voxel instead of a staircase.
double inside(double d, double width) { return std::clamp(0.5 - d / width, 0.0, 1.0); }

// Deterministic noise of standard deviation ~1 from a voxel's index (sum of 4 uniforms).
double noise(std::uint64_t i) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) {
    std::uint64_t z = i * 4 + std::uint64_t(k) + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    s += double(z >> 11) * (1.0 / 9007199254740992.0) - 0.5;
  }
  return s * std::sqrt(3.0);  // 4 uniforms of variance 1/12: variance 1/3, scaled to 1
}

// The head and its holder at p (LPS mm), in HU before noise; pv: the partial-volume width (mm).
double head_hu(const glm::dvec3& p, double pv) {
  const glm::dvec3 head(74.0, 92.0, 104.0);  // skin surface, semi-axes (LPS: x left, y posterior)
  const glm::dvec3 ventricle_c(0.0, 4.0, 12.0), ventricle_axes(8.0, 22.0, 11.0);
  const glm::dvec3 sinus_c(0.0, -78.0, 22.0), sinus_axes(14.0, 7.0, 9.0);
  const glm::dvec3 calc_c(0.0, 18.0, 8.0);
  // Head holder: a 2 mm cylindrical shell (axis along z, radius 97 mm about the head's centre)
  // cupping the occiput from behind, ending 40 mm below the vertex.
  const double holder_r = 97.0, holder_half = 1.0;
  const double d_skin = ellipsoid_distance(p, head);
  // Layers inward from the skin (mm of depth): scalp 0-3, fat 3-5, outer table 5-6.8,
  // diploe 6.8-9.6, inner table 9.6-11.2, CSF 11.2-13, grey matter 13-16, white matter.
  const double depth = -d_skin;
  double hu = -1000.0;
  auto layer = [&](double from_mm, double value) {
    const double f = inside(from_mm - depth, pv);  // 1 deeper than from_mm
    hu += (value - hu) * f;
  };
  layer(0.0, 45.0);
  layer(3.0, -90.0);
  layer(5.0, 1750.0);
  layer(6.8, 520.0);
  layer(9.6, 1650.0);
  layer(11.2, 8.0);
  layer(13.0, 40.0);
  layer(16.0, 28.0);
  // Ventricles, frontal sinus (air inside bone), a pineal calcification.
  hu += (6.0 - hu) * inside(ellipsoid_distance(p - ventricle_c, ventricle_axes), pv);
  hu += (-950.0 - hu) * inside(ellipsoid_distance(p - sinus_c, sinus_axes), pv);
  hu += (350.0 - hu) * inside(glm::length(p - calc_c) - 2.5, pv);
  // The holder, where there is air.
  const double radial = std::sqrt(p.x * p.x + p.y * p.y);
  if (p.y > 30.0 && p.z < 64.0 && p.z > -110.0 && d_skin > 0.5) {
    const double f = inside(std::abs(radial - holder_r) - holder_half, pv);
    hu += (250.0 - hu) * f;
  }
  return hu;
}

// Noise where there is matter (air stays quiet, as after the scanner's air threshold), rounded
// and clamped to the scanner's range.
std::int16_t with_noise(double hu, std::uint64_t index) {
  if (hu > -900.0) hu += 8.0 * noise(index);
  return std::int16_t(std::clamp(std::lround(hu), -1024l, 3071l));
}

}  // namespace

Scene make_head_ct_phantom(double spacing_mm) {
  Scene scene;
  Volume vol;
  vol.modality = "CT";
  auto& g = vol.geometry;
  const glm::dvec3 extent_mm(172.0, 226.0, 236.0);  // head and holder with a margin
  g.spacing_mm = glm::dvec3(spacing_mm);
  g.dims = glm::ivec3(glm::ceil(extent_mm / spacing_mm));
  g.origin_mm = -0.5 * (glm::dvec3(g.dims) - 1.0) * g.spacing_mm;
  std::vector<std::int16_t> voxels = advised_vector<std::int16_t>(g.voxel_count());
  const double pv = spacing_mm;  // partial-volume width
  tbb::parallel_for(0, g.dims.z, [&](int k) {
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const glm::dvec3 p = g.index_to_world({double(i), double(j), double(k)});
        voxels[g.linear_index(i, j, k)] = with_noise(head_hu(p, pv), g.linear_index(i, j, k));
      }
  });
  vol.voxels = std::move(voxels);
  scene.volume = std::move(vol);
  scene.transfer_function = *preset_transfer_function("ct-bone", -1024.0, 3071.0);
  return scene;
}

Volume make_clinical_head_ct(const ClinicalCtOptions& o) {
  Volume vol;
  vol.modality = "CT";
  auto& g = vol.geometry;
  g.dims = o.dims;
  g.spacing_mm = o.spacing_mm;
  // Centred in the axial plane; the top slice 2 mm above the vertex (z = 104 mm).
  g.origin_mm = -0.5 * (glm::dvec3(g.dims) - 1.0) * g.spacing_mm;
  g.origin_mm.z = 106.0 - double(g.dims.z - 1) * g.spacing_mm.z;
  const double pv = std::cbrt(o.spacing_mm.x * o.spacing_mm.y * o.spacing_mm.z);
  std::vector<std::int16_t> voxels = advised_vector<std::int16_t>(g.voxel_count());
  tbb::parallel_for(0, g.dims.z, [&](int k) {
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const glm::dvec3 p = g.index_to_world({double(i), double(j), double(k)});
        double hu = head_hu(p, pv);
        // The couch top under the holder: a hollow carbon-fibre plate (2 mm walls, 250 HU) across
        // the whole field, air inside.
        if (hu < -990.0) {
          const double outer = std::max(101.0 - p.y, p.y - 113.0), inner = std::max(103.0 - p.y, p.y - 111.0);
          hu += (250.0 - hu) * (inside(outer, pv) - inside(inner, pv));
        }
        voxels[g.linear_index(i, j, k)] = with_noise(hu, g.linear_index(i, j, k));
      }
  });
  vol.voxels = std::move(voxels);
  return vol;
}

}  // namespace rvx
