#pragma once
// Each brick's voxel range: bricks of 4x4x4 cells, the unit of the renderer's empty-space
// skipping (render/volume/empty_space.h), which classifies them by these ranges. They are a
// property of the voxels alone, so a reader may build them while it reads (VolumeBricksBuilder:
// each slab of bricks as soon as its slices have arrived, from cache) and hand them over with
// the volume (Volume::bricks); the renderer then skips its own pass over the voxels, and the
// volume's value range follows from them. Built either way, by the same routine, they are the
// same bits.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/volume.h"

namespace rvx {

// 4 cells per brick side: larger bricks leave many samples of opacity 0 classified (brain edge,
// sulci), smaller ones classify fewer samples but pay it back in more brick visits
// (docs/measurements.md).
constexpr int kBrickShift = 2;
constexpr int kBrickCells = 1 << kBrickShift;

// Bricks along an axis of n voxels (n - 1 cells; at least one brick).
inline int bricks_along(int voxels) { return std::max(1, (voxels - 1 + kBrickCells - 1) / kBrickCells); }
inline glm::ivec3 brick_count(const glm::ivec3& dims) {
  return {bricks_along(dims.x), bricks_along(dims.y), bricks_along(dims.z)};
}
// Voxels touched by the cells of brick b along an axis of n voxels: cells [b*4, b*4+3] use
// voxels up to one past the last cell.
inline void brick_voxel_range(int b, int n, int& first, int& last) {
  first = b * kBrickCells;
  last = std::min(first + kBrickCells, n - 1);
}

// The intensity range of each brick (over all voxels its cells touch), in the volume's own voxel
// type: exact, and for 8- and 16-bit volumes a quarter or a half of the bytes of float.
struct VolumeBricks {
  glm::ivec3 dims{0};   // voxels
  glm::ivec3 count{0};  // bricks per axis
  VoxelStorage lo, hi;  // brick (bz * count.y + by) * count.x + bx
  // The voxels they were built from: their buffer and voxel_fingerprint, so that other voxels
  // (a copy, a converted or edited volume) are not taken for them.
  const void* voxels = nullptr;
  std::uint64_t fingerprint = 0;
  double build_ms = 0.0;  // the time the reader spent on them (part of its load time)

  // True when these are the ranges of `volume`'s voxels (`fingerprint`: voxel_fingerprint of
  // them, when the caller has it).
  bool describe(const Volume& volume) const;
  bool describe(const Volume& volume, std::uint64_t voxel_fingerprint) const;
};

// A hash of the voxel type, count and 4,096 evenly spread voxels: cheap enough for every frame,
// and different for a different volume at the same address.
std::uint64_t voxel_fingerprint(const VoxelStorage& voxels);

// The ranges of brick row (bz, by) into lo_out[0, count.x), hi_out[0, count.x): the voxel rows
// its cells touch (5 x 5: 4 layers and rows plus the shared one) folded column by column into
// col_lo/col_hi (n.x values each, scratch), then each brick's 5 columns. Both the renderer
// (slabs in parallel) and VolumeBricksBuilder call it.
template <class T>
void brick_row_ranges(const T* voxels, const glm::ivec3& n, const glm::ivec3& count, int bz, int by, T* col_lo,
                      T* col_hi, T* lo_out, T* hi_out);

// The bricks of a whole volume, one slab after another (one thread).
VolumeBricks build_volume_bricks(const Volume& volume);

// Bricks built while a reader fills the voxels in storage order.
template <class T>
class VolumeBricksBuilder {
 public:
  explicit VolumeBricksBuilder(const glm::ivec3& dims);
  // voxels[0, filled) are final: ranges every slab of bricks whose slices all lie there.
  void read_up_to(const T* voxels, std::size_t filled);
  // All voxels read (the buffer the volume keeps): the remaining slabs, and the bricks.
  VolumeBricks finish(const std::vector<T>& voxels);

 private:
  glm::ivec3 dims_, count_;
  std::vector<T> lo_, hi_, col_lo_, col_hi_;
  int next_slab_ = 0;
  double ms_ = 0.0;
};

}  // namespace rvx
