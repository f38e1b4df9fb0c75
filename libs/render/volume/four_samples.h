#pragma once
// Four consecutive samples of a ray located, interpolated and looked up at once: with SSE2,
// one lane per sample doing exactly the scalar path's arithmetic (locate4, interpolate4, index4:
// the same bits), for 8- and 16-bit voxels whose x-neighbours are adjacent in memory. Where the
// target has no SSE2, `available` is false and the compositor keeps to one sample at a time.
#include <cstdint>
#include <type_traits>

#include "render/volume/classification_lut.h"
#include "render/volume/shading.h"
#include "render/volume/volume_sampler.h"

namespace rvx {

#if defined(__SSE2__)
struct FourSamples {
  static constexpr bool available = true;

  template <class Voxel>
  static bool takes(const VolumeSampler<Voxel>& sampler) {
    // The pair loads of interpolate4, and locate4_at's 32-bit cell offsets.
    return kFourLaneVoxel<Voxel> && sampler.cells.di == 1 && sampler.cells.offsets32;
  }

  // Samples k..k+3 of segments of length s from t0: mid_l = t0 + float(k + l) s + 0.5 s.
  [[gnu::always_inline]] FourSamples(const CellLocator& c, const glm::vec3& o, const glm::vec3& d, float t0,
                                     float s, int k) {
    positions4(o, d, t0, s, k, px, py, pz);
    cells = locate4_at(c, px, py, pz);
  }

  // The four samples' entries in the classification table.
  template <class Voxel>
  [[gnu::always_inline]] void lookup(const VolumeSampler<Voxel>& sampler, const ClassificationLut& lut,
                                     std::uint32_t index[4]) const {
    if constexpr (kFourLaneVoxel<Voxel>) lut.index4(sampler.interpolate4(cells), index);
  }
  // The same, keeping the four interpolated values too.
  template <class Voxel>
  [[gnu::always_inline]] void lookup(const VolumeSampler<Voxel>& sampler, const ClassificationLut& lut,
                                     std::uint32_t index[4], float value[4]) const {
    if constexpr (kFourLaneVoxel<Voxel>) {
      const __m128 v = sampler.interpolate4(cells);
      _mm_storeu_ps(value, v);
      lut.index4(v, index);
    }
  }


  // The four samples' colours c lit by their gradients (lanes with opacity 0 left unlit): the
  // gradients in the lanes of gradients4 and the lighting in those of PhongLanes.
  template <class Voxel>
  [[gnu::always_inline]] void light(const VolumeSampler<Voxel>& sampler, const PhongLanes& phong,
                                    const glm::vec3& dir_world, glm::vec4 c[4]) const {
    if constexpr (kFourLaneVoxel<Voxel>) {
      __m128 gx, gy, gz;
      sampler.gradients4(px, py, pz, cells, gx, gy, gz);
      phong.light(gx, gy, gz, dir_world, c);
    }
  }

  Cells4 cells;
  __m128 px, py, pz;  // the positions
};
#else
struct FourSamples {
  static constexpr bool available = false;
  template <class Voxel>
  static bool takes(const VolumeSampler<Voxel>&) { return false; }
  FourSamples(const CellLocator&, const glm::vec3&, const glm::vec3&, float, float, int) {}
  template <class Voxel>
  void lookup(const VolumeSampler<Voxel>&, const ClassificationLut&, std::uint32_t[4]) const {}
  template <class Voxel>
  void lookup(const VolumeSampler<Voxel>&, const ClassificationLut&, std::uint32_t[4], float[4]) const {}
  template <class Voxel>
  void light(const VolumeSampler<Voxel>&, const PhongLanes&, const glm::vec3&, glm::vec4[4]) const {}
};
#endif

}  // namespace rvx
