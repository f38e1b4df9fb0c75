#pragma once
// Image-space adaptive refinement (Levoy 1990; RenderSettings::refine_px): blocks of 2 or 4
// pixels on the viewport's grid are filled bilinearly from their corners when the corners agree;
// otherwise a 4-block splits into 2-blocks, then single rays. The caster supplies how a batch of
// pixels is cast and how a block's faces are checked; the block decisions live here.
//
// Each pixel is decided by the block that holds it and block corners are cast once per frame
// (kept in FrameCache, frame_cache_parts.h), so the image depends on neither the tiles nor the
// threads.
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "render/image.h"
#include "render/pixel_rect.h"
#include "render/surface/hits.h"
#include "render/tiles.h"

namespace rvx {

inline constexpr int kRefineMaxFaces = 8;  // faces a block may hold and still be interpolated

// What a block decision needs of a cast pixel's ray.
struct RefinePoint {
  glm::vec4 rgba{0.f};
  bool in_box = false;  // the ray meets the volume's box
  int faces = 0;        // surface hits, -1: more than kRefineMaxFaces
  std::uint32_t face[kRefineMaxFaces] = {};
};

// A non-owning reference to a callable: called once per batch of rays or per block, where an
// indirect call costs nothing next to the rays (and std::function could allocate).
template <class Signature>
class FunctionRef;
template <class R, class... Args>
class FunctionRef<R(Args...)> {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FunctionRef>>>
  FunctionRef(F&& f)  // NOLINT: implicit, like a lambda argument
      : object_(const_cast<void*>(static_cast<const void*>(std::addressof(f)))),
        call_([](void* o, Args... a) -> R { return (*static_cast<std::remove_reference_t<F>*>(o))(std::forward<Args>(a)...); }) {}
  R operator()(Args... a) const { return call_(object_, std::forward<Args>(a)...); }

 private:
  void* object_;
  R (*call_)(void*, Args...);
};

// Casts the rays of pixels (xs[i], ys[i]), i < n <= kRowRays, into *out[i].
using CastPoints = FunctionRef<void(const int* xs, const int* ys, int n, RefinePoint* const* out)>;
// Given four corners that meet the same number of faces (0 <= n <= kRefineMaxFaces): whether
// every face whose projected rectangle overlaps `block` (its corners included) is met by all four.
// Then every ray inside meets the same faces: a projected triangle is convex, and so holds the
// block, the convex hull of its corners.
using FacesCoverBlock = FunctionRef<bool(const RefinePoint* const c[4], const PixelRect& block)>;

// The frame's block corners: the pixels at multiples of `block`.
struct BlockCorners {
  RefinePoint* points = nullptr;
  int block = 0;
  int cols = 0;
  RefinePoint& at(int x, int y) const { return points[std::size_t(y / block) * std::size_t(cols) + std::size_t(x / block)]; }
};
// Sizes `storage` for a width x height viewport's corners.
BlockCorners block_corners(std::vector<RefinePoint>& storage, int block, int width, int height);

// Colours (every channel) within `tolerance` and none NaN, and all four rays in the volume's box or none.
bool corners_agree(const RefinePoint* const c[4], float tolerance);

struct RefineCounts {
  std::uint64_t pixels_cast = 0;        // pixels written from their own ray
  std::uint64_t rays_interpolated = 0;  // pixels filled from their block's corners
};

// One thread's scratch for refine_tile: the tile's pixels with its far row and column (grown
// once, kept).
struct RefineScratch {
  std::vector<RefinePoint> points;
  std::vector<std::uint8_t> known;  // RefineScratch::Ray
  std::vector<std::uint8_t> state;  // RefineScratch::State
  std::vector<int> queue;           // local indices to cast
  std::vector<int> blocks, split;   // the tile's blocks; those of side 4 split in four
};

// How refine_tile casts, in batches of up to kRowRays pixels, and checks faces where the scene
// has some (check_faces null: a block with faces is never interpolated).
struct RefineCaster {
  CastPoints cast;
  bool has_faces = false;
  const FacesCoverBlock* check_faces = nullptr;
};

// Casts the block corners inside `tile` and writes their pixels (all tiles, before refine_tile).
void cast_block_corners(const Tile& tile, const BlockCorners& corners, const RefineCaster& caster, Image& image,
                        RefineCounts& counts);

// Decides the blocks of `tile` whose far corner lies inside `bounds`, fills the interpolated
// pixels and casts the rest. A block reaching past the bounds is cast whole; a sub-block corner
// on the tile's far edge is cast again by the next tile if it needs it.
void refine_tile(const Tile& tile, const PixelRect& bounds, const BlockCorners& corners, float tolerance,
                 const RefineCaster& caster, RefineScratch& scratch, Image& image, RefineCounts& counts);

}  // namespace rvx
