#pragma once
// Image-space refinement (RenderSettings::refine_px): what a block decision needs of a cast
// pixel's ray. The frame's block corners are kept in FrameCache (frame_cache_parts.h), so that
// each is cast once, before the tiles decide their blocks.
#include <cstdint>

#include <glm/glm.hpp>

namespace rvx {

inline constexpr int kRefineMaxFaces = 8;  // faces a block may hold and still be interpolated

struct RefinePoint {
  glm::vec4 rgba{0.f};
  bool in_box = false;  // the ray meets the volume's box
  int faces = 0;        // surface hits, -1: more than kRefineMaxFaces
  std::uint32_t face[kRefineMaxFaces] = {};
};

}  // namespace rvx
