#include "scene/volume.h"

#include "scene/huge_pages.h"
#include "scene/volume_bricks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

namespace rvx {

glm::dmat4 VolumeGeometry::index_to_world_matrix() const {
  glm::dmat4 m(1.0);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[c][r] = direction[c][r] * spacing_mm[c];
  m[3] = glm::dvec4(origin_mm, 1.0);
  return m;
}

glm::dmat4 VolumeGeometry::world_to_index_matrix() const {
  return glm::inverse(index_to_world_matrix());
}

glm::dvec3 VolumeGeometry::index_to_world(const glm::dvec3& ijk) const {
  return origin_mm + direction * (spacing_mm * ijk);
}

glm::dvec3 VolumeGeometry::world_to_index(const glm::dvec3& lps_mm) const {
  return glm::inverse(direction) * (lps_mm - origin_mm) / spacing_mm;
}

std::array<glm::dvec3, 8> VolumeGeometry::world_corners() const {
  std::array<glm::dvec3, 8> corners;
  const glm::dvec3 lo(-0.5), hi = glm::dvec3(dims) - 0.5;
  for (int c = 0; c < 8; ++c) {
    glm::dvec3 ijk((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    corners[c] = index_to_world(ijk);
  }
  return corners;
}

glm::dvec3 VolumeGeometry::world_center() const {
  return index_to_world((glm::dvec3(dims) - 1.0) * 0.5);
}

double VolumeGeometry::min_spacing_mm() const {
  return std::min({spacing_mm.x, spacing_mm.y, spacing_mm.z});
}

std::string VolumeGeometry::validate() const {
  std::ostringstream why;
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0) {
    why << "volume has zero size (" << dims.x << "x" << dims.y << "x" << dims.z << ")";
    return why.str();
  }
  for (int a = 0; a < 3; ++a)
    if (!(spacing_mm[a] > 0.0) || !std::isfinite(spacing_mm[a])) {
      why << "voxel spacing must be positive and finite (axis " << a << ": " << spacing_mm[a]
          << " mm)";
      return why.str();
    }
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(origin_mm[a])) return "volume origin is not finite";
  const double det = glm::determinant(direction);
  if (!std::isfinite(det) || std::abs(det) < 1e-6) return "direction matrix is singular";
  return {};
}

double Volume::value(int i, int j, int k) const {
  const std::size_t idx = geometry.linear_index(i, j, k);
  return std::visit([idx](const auto& v) { return double(v[idx]); }, voxels);
}

std::pair<double, double> Volume::value_range() const {
  // Every voxel lies in some brick, so for integer voxels the least brick minimum and the
  // greatest brick maximum are the range (float bricks also hold NaN and infinities, which the
  // range leaves out).
  if (bricks && !std::holds_alternative<std::vector<float>>(voxels) && bricks->describe(*this))
    return std::visit(
        [](const auto& lo, const auto& hi) -> std::pair<double, double> {
          if (lo.empty()) return {0.0, 0.0};
          using T = typename std::decay_t<decltype(lo)>::value_type;
          T a = std::numeric_limits<T>::max();
          for (const T x : lo) a = std::min(a, x);
          using U = typename std::decay_t<decltype(hi)>::value_type;
          U b = std::numeric_limits<U>::lowest();
          for (const U x : hi) b = std::max(b, x);
          return {double(a), double(b)};
        },
        bricks->lo, bricks->hi);
  return std::visit(
      [](const auto& v) -> std::pair<double, double> {
        if (v.empty()) return {0.0, 0.0};
        if constexpr (std::is_floating_point_v<typename std::decay_t<decltype(v)>::value_type>) {
          // Finite values only: NaN and infinite voxels (kept as the file has them, rendered
          // transparent) would make the range, and a table built from it, meaningless.
          float lo = std::numeric_limits<float>::infinity(), hi = -lo;
          for (const float x : v)
            if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
          if (lo > hi) return {0.0, 0.0};
          return {double(lo), double(hi)};
        } else {
          // By value, not std::minmax_element: an iterator-tracking scan does not vectorise, and
          // this runs over every voxel at load (a CT's 80M voxels).
          using T = typename std::decay_t<decltype(v)>::value_type;
          T lo = std::numeric_limits<T>::max(), hi = std::numeric_limits<T>::lowest();
          for (const T x : v) lo = std::min(lo, x), hi = std::max(hi, x);
          return {double(lo), double(hi)};
        }
      },
      voxels);
}

std::size_t Volume::non_finite_count() const {
  if (const auto* f = std::get_if<std::vector<float>>(&voxels))
    return std::size_t(std::count_if(f->begin(), f->end(), [](float x) { return !std::isfinite(x); }));
  return 0;
}

std::size_t Volume::voxel_bytes() const {
  return std::visit([](const auto& v) { return v.size() * sizeof(v[0]); }, voxels);
}

const char* Volume::datatype_name() const {
  static constexpr const char* names[] = {"uint8", "int16", "uint16", "float32"};
  return names[voxels.index()];
}

bool store_in_smallest_exact_type(Volume& volume) {
  auto* f = std::get_if<std::vector<float>>(&volume.voxels);
  if (!f || f->empty()) return false;
  // One pass: every value whole and within [-32768, 65535] (NaN fails the range test first, so
  // the conversion below never sees it), and the range.
  float lo = (*f)[0], hi = (*f)[0];
  for (const float v : *f) {
    if (!(v >= -32768.f && v <= 65535.f) || float(std::int32_t(v)) != v) return false;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  auto move_to = [&](auto type) {
    using T = decltype(type);
    std::vector<T> out = advised_vector<T>(f->size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = T(std::int32_t((*f)[i]));
    // The float voxels' bricks, converted as the voxels are (exact and monotone: the ranges of
    // the new voxels, bit for bit what building them again would give).
    std::shared_ptr<VolumeBricks> converted;
    if (volume.bricks && volume.bricks->describe(volume)) {
      converted = std::make_shared<VolumeBricks>();
      converted->dims = volume.bricks->dims;
      converted->count = volume.bricks->count;
      converted->build_ms = volume.bricks->build_ms;
      auto to_t = [](const VoxelStorage& s) {
        const auto& v = std::get<std::vector<float>>(s);
        std::vector<T> t(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) t[i] = T(std::int32_t(v[i]));
        return t;
      };
      converted->lo = to_t(volume.bricks->lo);
      converted->hi = to_t(volume.bricks->hi);
      converted->voxels = out.data();
    }
    volume.voxels = std::move(out);
    if (converted) converted->fingerprint = voxel_fingerprint(volume.voxels);
    volume.bricks = std::move(converted);
  };
  if (lo >= 0.f && hi <= 255.f) move_to(std::uint8_t{});
  else if (lo >= -32768.f && hi <= 32767.f) move_to(std::int16_t{});
  else if (lo >= 0.f) move_to(std::uint16_t{});
  else return false;
  return true;
}

}  // namespace rvx
