#pragma once
// Trilinear sampling of the voxels in index space, and the classification lookup table baked for
// one sample step. Both are plain data read by the per-sample loop.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/classification.h"
#include "scene/volume.h"

namespace rvx {

template <class Voxel>
struct VolumeSampler {
  const Voxel* data = nullptr;
  int nx = 0, ny = 0, nz = 0;
  std::size_t stride_y = 0, stride_z = 0;

  explicit VolumeSampler(const Volume& v)
      : data(std::get<std::vector<Voxel>>(v.voxels).data()),
        nx(v.geometry.dims.x), ny(v.geometry.dims.y), nz(v.geometry.dims.z),
        stride_y(std::size_t(nx)), stride_z(std::size_t(nx) * std::size_t(ny)) {}

  // Value at continuous index p; clamped to the edge voxels outside [0, n-1].
  float sample(const glm::vec3& p) const {
    const float x = std::clamp(p.x, 0.f, float(nx - 1));
    const float y = std::clamp(p.y, 0.f, float(ny - 1));
    const float z = std::clamp(p.z, 0.f, float(nz - 1));
    const int i = std::min(int(x), std::max(nx - 2, 0));
    const int j = std::min(int(y), std::max(ny - 2, 0));
    const int k = std::min(int(z), std::max(nz - 2, 0));
    const float fx = x - float(i), fy = y - float(j), fz = z - float(k);
    const std::size_t di = nx > 1 ? 1 : 0, dj = ny > 1 ? stride_y : 0, dk = nz > 1 ? stride_z : 0;
    const Voxel* b = data + std::size_t(k) * stride_z + std::size_t(j) * stride_y + std::size_t(i);
    const float c00 = float(b[0]) + (float(b[di]) - float(b[0])) * fx;
    const float c10 = float(b[dj]) + (float(b[dj + di]) - float(b[dj])) * fx;
    const float c01 = float(b[dk]) + (float(b[dk + di]) - float(b[dk])) * fx;
    const float c11 = float(b[dk + dj]) + (float(b[dk + dj + di]) - float(b[dk + dj])) * fx;
    const float c0 = c00 + (c10 - c00) * fy;
    const float c1 = c01 + (c11 - c01) * fy;
    return c0 + (c1 - c0) * fz;
  }
};

// Transfer function sampled at `size` values over its control-point range; alpha already
// converted from "per unit distance" to "per sample step".
struct ClassificationLut {
  float lo = 0.f, scale = 0.f;
  std::vector<glm::vec4> rgba_step;  // rgb, opacity of one full step

  ClassificationLut() = default;
  ClassificationLut(const TransferFunction& tf, double step_mm, int size = 4096) {
    const double first = tf.points.empty() ? 0.0 : tf.points.front().value;
    const double last = tf.points.empty() ? 1.0 : tf.points.back().value;
    const double span = std::max(last - first, 1e-9);
    lo = float(first);
    scale = float((size - 1) / span);
    rgba_step.resize(std::size_t(size));
    const double exponent = step_mm / tf.opacity_unit_distance_mm;
    for (int i = 0; i < size; ++i) {
      glm::vec4 c = tf.evaluate(first + span * i / (size - 1));
      c.a = float(1.0 - std::pow(1.0 - double(c.a), exponent));
      rgba_step[std::size_t(i)] = c;
    }
  }

  const glm::vec4& lookup(float value) const {
    const float f = std::clamp((value - lo) * scale + 0.5f, 0.f, float(rgba_step.size() - 1));
    return rgba_step[std::size_t(f)];
  }
};

}  // namespace rvx
