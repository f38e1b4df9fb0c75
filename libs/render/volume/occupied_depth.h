#pragma once
// Where along each pixel's ray an occupied brick can first lie: per pixel, the least ray
// parameter at which the ray can enter a box around an occupied super-brick on the shell
// (EmptySpaceMap::shell), splatted over the box's projected rectangle once per frame. Every
// sample of the ray before `front` lies in an empty brick, so the march starts at the first
// segment that can hold a visible sample and a ray that meets no box is passed over whole: the
// image and the counts are bitwise those of the brick-by-brick skips (docs/measurements.md).
//
// Why the shell suffices: the first point where a ray enters the union of the (closed, grown)
// boxes of all occupied super-bricks lies on the boundary of every box holding it; in a box of a
// super-brick with all six face neighbours occupied it would lie on a face, and so in the
// neighbour's box across that face, inside it along that axis; after at most three such steps it
// lies in a box of the shell.
//
// Why it is exact under float rounding: a super-brick's box is grown by one voxel on every side
// (so it also holds the half voxel outside the volume that the sampling clamps to its border
// cells), the rectangle by one pixel, and the ray parameters are rounded outward; the sample
// positions' float rounding (~1e-4 voxel) and the segment grid's (~1e-5 mm) are far inside that.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "render/volume/empty_space.h"
#include "scene/camera.h"

namespace rvx {

struct OccupiedDepth {
  // The pixels [x0, x0 + width) x [y0, y0 + height) (the scene's projected bounds).
  int x0 = 0, y0 = 0, width = 0, height = 0;
  // Per pixel: +inf where the ray meets no shell box.
  std::vector<float> front;
  std::size_t splats = 0;  // shell boxes splatted (for tests)
  // A shell box's pixel rectangle [xa, xb] x [ya, yb] and its least ray parameter, rounded down.
  struct Box {
    int xa, xb, ya, yb;
    float front;
  };
  std::vector<Box> boxes;  // this frame's, kept for their buffer

  bool covers(int x, int y) const { return x >= x0 && y >= y0 && x < x0 + width && y < y0 + height; }
  std::size_t at(int x, int y) const { return std::size_t(y - y0) * std::size_t(width) + std::size_t(x - x0); }
};

// `out` for the pixels [x0, x1] x [y0, y1] of `view` from `map`'s shell (built: has_shell);
// index_to_world: the volume's. The vectors are reused (no allocation once large enough).
void build_occupied_depth(const EmptySpaceMap& map, const View& view, const glm::dmat4& index_to_world, int x0, int y0,
                          int x1, int y1, OccupiedDepth& out);

}  // namespace rvx
