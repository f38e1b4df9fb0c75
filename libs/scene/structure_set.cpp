#include "scene/structure_set.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace rvx {
namespace {

struct ContourPlane {
  double k = 0.0;  // slice coordinate of the plane
  std::vector<std::vector<glm::dvec2>> polygons;  // (i, j) index coordinates
};

// Contour planes further apart than this (in slices) are distinct planes.
constexpr double kSamePlane = 0.05;
// A contour may tilt against the slices by this much (slices) before it is refused.
constexpr double kPlanarTolerance = 0.5;

void fill_slice(const ContourPlane& plane, int k, const VolumeGeometry& grid, std::vector<RoiRun>& runs) {
  double jmin = 1e300, jmax = -1e300;
  for (const auto& p : plane.polygons)
    for (const auto& v : p) {
      jmin = std::min(jmin, v.y);
      jmax = std::max(jmax, v.y);
    }
  const int j0 = std::max(0, int(std::ceil(jmin))), j1 = std::min(grid.dims.y - 1, int(std::floor(jmax)));
  std::vector<double> xs;
  for (int j = j0; j <= j1; ++j) {
    const double y = j;
    xs.clear();
    for (const auto& p : plane.polygons)
      for (std::size_t e = 0; e < p.size(); ++e) {
        const glm::dvec2 a = p[e], b = p[(e + 1) % p.size()];
        // Half-open in y: a vertex on the row counts for the edge leaving upward only.
        if ((a.y <= y) != (b.y <= y)) xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
      }
    std::sort(xs.begin(), xs.end());
    for (std::size_t n = 0; n + 1 < xs.size(); n += 2) {
      const int i0 = std::max(0, int(std::ceil(xs[n]))), i1 = std::min(grid.dims.x, int(std::ceil(xs[n + 1])));
      if (i1 > i0) runs.push_back({j, k, i0, i1});
    }
  }
}

}  // namespace

Result<std::vector<RoiRun>> rasterize_roi(const Roi& roi, const VolumeGeometry& grid) {
  const glm::dmat4 to_index = grid.world_to_index_matrix();
  std::vector<ContourPlane> planes;
  for (std::size_t c = 0; c < roi.contours.size(); ++c) {
    const auto& contour = roi.contours[c];
    auto where = [&] { return "ROI '" + roi.name + "' contour " + std::to_string(c + 1); };
    if (contour.size() < 3) return Error{where() + " has fewer than 3 points"};
    std::vector<glm::dvec2> polygon;
    double kmin = 1e300, kmax = -1e300, ksum = 0.0;
    for (const auto& p : contour) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return Error{where() + " has a non-finite point"};
      const glm::dvec3 q = glm::dvec3(to_index * glm::dvec4(p, 1.0));
      polygon.push_back({q.x, q.y});
      kmin = std::min(kmin, q.z);
      kmax = std::max(kmax, q.z);
      ksum += q.z;
    }
    if (kmax - kmin > kPlanarTolerance) {
      std::ostringstream why;
      why << where() << " does not lie in one slice plane of the volume (it spans slices " << kmin << " to "
          << kmax << ")";
      return Error{why.str()};
    }
    const double k = ksum / double(contour.size());
    auto plane = std::find_if(planes.begin(), planes.end(), [&](const ContourPlane& p) { return std::abs(p.k - k) < kSamePlane; });
    if (plane == planes.end()) {
      planes.push_back({k, {}});
      plane = planes.end() - 1;
    }
    plane->polygons.push_back(std::move(polygon));
  }
  std::vector<RoiRun> runs;
  if (planes.empty()) return runs;
  std::sort(planes.begin(), planes.end(), [](const ContourPlane& a, const ContourPlane& b) { return a.k < b.k; });
  // Half the ROI's usual contour spacing, at least half a slice.
  double spacing = 1.0;
  if (planes.size() > 1) {
    std::vector<double> gaps;
    for (std::size_t p = 1; p < planes.size(); ++p) gaps.push_back(planes[p].k - planes[p - 1].k);
    std::nth_element(gaps.begin(), gaps.begin() + long(gaps.size() / 2), gaps.end());
    spacing = std::max(1.0, gaps[gaps.size() / 2]);
  }
  const double reach = 0.5 * spacing + 1e-6;
  for (int k = 0; k < grid.dims.z; ++k) {
    const ContourPlane* nearest = nullptr;
    for (const auto& p : planes)
      if (!nearest || std::abs(p.k - k) < std::abs(nearest->k - k)) nearest = &p;
    if (std::abs(nearest->k - k) <= reach) fill_slice(*nearest, k, grid, runs);
  }
  return runs;
}

Result<LabelVolume> rasterize_rois(const std::vector<Roi>& rois, const VolumeGeometry& grid) {
  if (rois.size() >= 65535) return Error{"too many ROIs for a label volume"};
  LabelVolume lv;
  lv.geometry = grid;
  lv.labels.assign(grid.voxel_count(), 0);
  std::vector<std::vector<RoiRun>> runs;
  std::vector<std::size_t> voxels;
  for (const Roi& roi : rois) {
    auto r = rasterize_roi(roi, grid);
    if (!r) return Error{r.error()};
    std::size_t n = 0;
    for (const RoiRun& run : *r) n += std::size_t(run.i1 - run.i0);
    voxels.push_back(n);
    runs.push_back(std::move(r.value()));
  }
  std::vector<std::size_t> order(rois.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return voxels[a] > voxels[b]; });
  for (std::size_t r : order)
    for (const RoiRun& run : runs[r])
      std::fill_n(lv.labels.begin() + long(grid.linear_index(run.i0, run.j, run.k)), run.i1 - run.i0, Label(r + 1));
  LabelInfo rest;
  rest.value = 0;
  rest.name = "outside the ROIs";
  rest.use_scene_table = true;
  lv.table.labels.push_back(rest);
  for (std::size_t r = 0; r < rois.size(); ++r) {
    LabelInfo info;
    info.value = Label(r + 1);
    info.name = rois[r].name;
    // Opacity per mm: a 3 cm target is nearly opaque, a 10 cm organ stays see-through.
    info.rgba = glm::vec4(rois[r].color, rois[r].is_target() ? 0.15f : 0.01f);
    lv.table.labels.push_back(info);
  }
  return lv;
}

}  // namespace rvx
