#pragma once
// Which pixels get rays, and in which order: only inside the projected bounds of the volume and
// the meshes, in square tiles sorted from the viewport centre outward (the order a progressive
// display fills the image in).
#include <vector>

#include "render/pixel_rect.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace rvx {

struct PreparedFaces;

// Viewport rectangle covering the projection of the volume box and of every mesh's box.
// `faces`: the scene's prepared faces, whose mesh boxes then spare a pass over the vertices.
PixelRect projected_scene_bounds(const Scene& scene, const View& view, const PreparedFaces* faces = nullptr);

// Scene::bounds() (beam surfaces only when nothing else), from the prepared faces' mesh boxes
// when given (the same values).
BoundingSphere scene_bounds(const Scene& scene, const PreparedFaces* faces);

struct Tile {
  int x0, y0, x1, y1;  // inclusive pixel range
};

// Tiles of `tile_px` covering `bounds`, nearest to the viewport centre first. `aligned`: the
// tiles of the viewport's own grid of tile_px squares (from pixel 0), clipped to `bounds`, so
// that tile edges fall on multiples of tile_px (image-space refinement's blocks, see caster.h).
std::vector<Tile> centre_out_tiles(const PixelRect& bounds, int width, int height, int tile_px,
                                   bool aligned = false);

}  // namespace rvx
