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
// Four samples located ahead of their step (for their prefetch) and kept for it: their first
// segment k (-1: none kept), lane 0's cell indices (its brick), the cells and, where the samples
// are lit (Positions), their positions.
template <bool Positions>
struct FourSamplesAhead {
  struct None {};
  struct Lanes {
    __m128 v;
  };
  int k = -1;
  int i0 = 0, j0 = 0, k0 = 0;
  Cells4 cells{};
  [[no_unique_address]] std::conditional_t<Positions, Lanes, None> px{}, py{}, pz{};
  SampleCell lane0() const { return {0, i0, j0, k0, 0.f, 0.f, 0.f}; }
};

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
  // The same from the frame's and the ray's constants in lanes (the same bits), in two steps:
  // the cells' axes (lane 0's cell: lane0(), for its brick), then at() their offsets.
  [[gnu::always_inline]] FourSamples(const CellLanes& c, const RayLanes& r, int k) {
    positions4(r, k, px, py, pz);
    axes = axes4_at(c, px, py, pz);
  }
  [[gnu::always_inline]] void at(const CellLanes& c) { cells = cells4_of(c, axes); }
  // A group located before (FourSamplesAhead: for its prefetch, by the step before), as keep()
  // left it: the same cells and positions, so the same bits.
  template <bool Positions>
  [[gnu::always_inline]] explicit FourSamples(const FourSamplesAhead<Positions>& a) : cells(a.cells) {
    if constexpr (Positions) px = a.px.v, py = a.py.v, pz = a.pz.v;
  }
  template <bool Positions>
  [[gnu::always_inline]] void keep(FourSamplesAhead<Positions>& a, int k) const {
    a.k = k;
    a.i0 = axes.i0(), a.j0 = axes.j0(), a.k0 = axes.k0();
    a.cells = cells;
    if constexpr (Positions) a.px.v = px, a.py.v = py, a.pz.v = pz;
  }
  // Lane 0's cell as CellLocator::locate gives it, its indices only (what the bricks read).
  [[gnu::always_inline]] SampleCell lane0() const { return {0, axes.i0(), axes.j0(), axes.k0(), 0.f, 0.f, 0.f}; }

  // The four samples' entries in the classification table.
  template <class Voxel>
  [[gnu::always_inline]] void lookup(const VolumeSampler<Voxel>& sampler, const ClassificationLut& lut,
                                     std::uint32_t index[4]) const {
    if constexpr (kFourLaneVoxel<Voxel>) lut.index4(sampler.interpolate4(cells), index);
  }
  // The same with the table's constants in lanes (ClassificationLut::Lanes, once per frame).
  template <class Voxel>
  [[gnu::always_inline]] void lookup(const VolumeSampler<Voxel>& sampler, const ClassificationLut::Lanes& lut,
                                     std::uint32_t index[4]) const {
    if constexpr (kFourLaneVoxel<Voxel>) ClassificationLut::index4(lut, sampler.interpolate4(cells), index);
  }
  // The same with the table's constants in lanes, keeping the four interpolated values too.
  template <class Voxel>
  [[gnu::always_inline]] void lookup(const VolumeSampler<Voxel>& sampler, const ClassificationLut::Lanes& lut,
                                     std::uint32_t index[4], float value[4]) const {
    if constexpr (kFourLaneVoxel<Voxel>) {
      const __m128 v = sampler.interpolate4(cells);
      _mm_storeu_ps(value, v);
      ClassificationLut::index4(lut, v, index);
    }
  }
  // The four samples' entries as byte offsets into the table's rgba_step
  // (ClassificationLut::byte_offsets4_finite: an interpolated 8- or 16-bit value is finite, so
  // the entries are index4's).
  template <class Voxel>
  [[gnu::always_inline]] void table_offsets(const VolumeSampler<Voxel>& sampler, const ClassificationLut::Lanes& lut,
                                            std::uint32_t offset[4]) const {
    if constexpr (kFourLaneVoxel<Voxel>)
      _mm_storeu_si128(reinterpret_cast<__m128i*>(offset),
                       ClassificationLut::byte_offsets4_finite(lut, sampler.interpolate4(cells)));
    else
      for (int l = 0; l < 4; ++l) offset[l] = 0;  // no four-lane path for this voxel type (never taken)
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

  Axes4 axes;  // only from the lanes' constructor
  Cells4 cells;
  __m128 px, py, pz;  // the positions
};
#else
template <bool Positions>
struct FourSamplesAhead {
  int k = -1;
  SampleCell lane0() const { return {}; }
};
struct FourSamples {
  static constexpr bool available = false;
  template <bool Positions>
  explicit FourSamples(const FourSamplesAhead<Positions>&) {}
  template <bool Positions>
  void keep(FourSamplesAhead<Positions>&, int) const {}
  template <class Voxel>
  static bool takes(const VolumeSampler<Voxel>&) { return false; }
  FourSamples(const CellLocator&, const glm::vec3&, const glm::vec3&, float, float, int) {}
  FourSamples(const CellLanes&, const RayLanes&, int) {}
  void at(const CellLanes&) {}
  SampleCell lane0() const { return {}; }
  template <class Voxel>
  void lookup(const VolumeSampler<Voxel>&, const ClassificationLut&, std::uint32_t[4]) const {}
  template <class Voxel>
  void lookup(const VolumeSampler<Voxel>&, const ClassificationLut&, std::uint32_t[4], float[4]) const {}
  template <class Voxel>
  void lookup(const VolumeSampler<Voxel>&, const ClassificationLut::Lanes&, std::uint32_t[4]) const {}
  template <class Voxel>
  void lookup(const VolumeSampler<Voxel>&, const ClassificationLut::Lanes&, std::uint32_t[4], float[4]) const {}
  template <class Voxel>
  void table_offsets(const VolumeSampler<Voxel>&, const ClassificationLut::Lanes&, std::uint32_t[4]) const {}
  template <class Voxel>
  void light(const VolumeSampler<Voxel>&, const PhongLanes&, const glm::vec3&, glm::vec4[4]) const {}
};
#endif

}  // namespace rvx
