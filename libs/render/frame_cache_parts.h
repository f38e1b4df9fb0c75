#pragma once
// The renderer's side of FrameCache: the parts it keeps across frames.
#include "render/frame_cache.h"
#include "render/surface/bounding_rects.h"
#include "render/surface/viewport_grid.h"
#include "render/volume/empty_space.h"

namespace rvx {

struct FrameCache::Parts {
  EmptySpaceCache empty_space;
  BoundingRects rects;
  ViewportGrid grid;
};

}  // namespace rvx
