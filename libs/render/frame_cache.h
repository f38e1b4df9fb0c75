#pragma once
// What a render loop keeps from one frame to the next: the empty-space bricks (rebuilt only when
// the volume or the classification's transparency changes) and the surface methods' per-frame
// buffers (projected vertices, rectangles, cell lists). Reusing the buffers matters at a million
// faces: fresh ones are ~50 MB of new pages, faulted in again every frame.
// One per view: render() fills it before the tiles start and reads it while they run, so two
// renders must not share one at the same time.
#include "render/bounding_rects.h"
#include "render/empty_space.h"
#include "render/viewport_grid.h"

namespace rvx {

struct FrameCache {
  EmptySpaceCache empty_space;
  BoundingRects rects;
  ViewportGrid grid;
};

}  // namespace rvx
