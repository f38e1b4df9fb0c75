#pragma once
// The renderer's side of FrameCache: the parts it keeps across frames.
#include <vector>

#include "render/frame_cache.h"
#include "render/refine.h"
#include "render/surface/bounding_rects.h"
#include "render/surface/viewport_grid.h"
#include "render/volume/empty_space.h"
#include "render/volume/occupied_depth.h"
#include "render/volume/preintegration.h"

namespace rvx {

struct FrameCache::Parts {
  EmptySpaceCache empty_space;
  OccupiedDepth occupied_depth;  // per frame, its buffers kept
  PreIntegrationCache preintegration;
  BoundingRects rects;
  ViewportGrid grid;
  std::vector<RefinePoint> refine_corners;  // image-space refinement's block corners, per frame
};

}  // namespace rvx
