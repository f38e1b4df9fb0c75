#pragma once
// What a render loop keeps from one frame to the next: the empty-space bricks (rebuilt only when
// the volume or the classification's transparency changes) and the surface methods' per-frame
// buffers (projected vertices, rectangles, cell lists). Reusing the buffers matters at a million
// faces: fresh ones are ~50 MB of new pages, faulted in again every frame.
// One per view: render() fills it before the tiles start and reads it while they run, so two
// renders must not share one at the same time. Opaque here, so that clients (the application)
// see none of the renderer's internals; the renderer reads its parts (frame_cache_parts.h).
#include <memory>

namespace rvx {

class FrameCache {
 public:
  FrameCache();
  ~FrameCache();
  FrameCache(FrameCache&&) noexcept;
  FrameCache& operator=(FrameCache&&) noexcept;

  // Forgets the empty-space bricks: for voxels edited in place (a different volume, or the same
  // one with new contents, is noticed without this).
  void invalidate_volume();
  // How often the empty-space bricks and their occupancy were (re)built: what a view keeps.
  int brick_builds() const;
  int occupancy_builds() const;
  int octant_builds() const;  // octant distances built (one per octant of ray directions a view needed)

  struct Parts;
  Parts& parts() { return *parts_; }

 private:
  std::unique_ptr<Parts> parts_;
};

}  // namespace rvx
