// Image-space adaptive refinement (RenderSettings::refine_px): which pixels are interpolated,
// counted on designed scenes, and the cast pixels bitwise those of the full render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/caster.h"
#include "render/refine.h"
#include "render/test_scenes.h"
#include "scene/demo_scene.h"

namespace rvx {
namespace {

bool same_bits(const glm::vec4& a, const glm::vec4& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A homogeneous 16 mm cube seen along an axis, zoomed so that it fills the 64 x 64 viewport:
// every pixel has the same colour (jitter off: the same sampling phase everywhere).
Scene uniform_cube() {
  Scene scene;
  scene.volume = testing::field_volume(16, [](const glm::dvec3&) { return 1.f; });
  scene.transfer_function = testing::inside_table(0.2f, glm::vec3(0.9f, 0.6f, 0.3f));
  return scene;
}

Camera filling_camera() {
  Camera cam;
  cam.width = cam.height = 64;
  cam.zoom = 3.0;
  return cam;
}

RenderSettings refined(int block) {
  RenderSettings s;
  s.jitter = false;
  s.refine_px = block;
  return s;
}

TEST(Refine, UniformSceneInterpolatesEveryWholeBlock) {
  const Scene scene = uniform_cube();
  const Camera cam = filling_camera();
  Image full, ref2, ref4;
  const auto f = render(scene, cam, refined(0), full);
  const auto r2 = render(scene, cam, refined(2), ref2);
  const auto r4 = render(scene, cam, refined(4), ref4);
  ASSERT_TRUE(f.ok() && r2.ok() && r4.ok());
  // The cube covers the viewport: the scene's bounds are all 64 x 64 pixels.
  ASSERT_EQ(f->rays, 64u * 64u);
  // Blocks whose far corner lies inside the 64 pixels: origins 0, B, ..., up to 63 - B. Each
  // fills its B^2 - 1 pixels other than its own corner.
  EXPECT_EQ(r4->rays_interpolated, 15u * 15u * 15u);  // origins 0..56: 15 a side
  EXPECT_EQ(r2->rays_interpolated, 31u * 31u * 3u);   // origins 0..60: 31 a side
  EXPECT_EQ(r4->rays_skipped, 0u);
  EXPECT_EQ(r2->rays_skipped, 0u);
  // The rest are cast, each once (no block needed a sub-block corner).
  EXPECT_EQ(r4->rays, 64u * 64u - 15u * 15u * 15u);
  EXPECT_EQ(r2->rays, 64u * 64u - 31u * 31u * 3u);
  const glm::vec4 c = full.at(32, 32);
  EXPECT_GT(c.a, 0.9f);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int k = 0; k < 4; ++k) {
        ASSERT_NEAR(full.at(x, y)[k], c[k], 1e-5f) << x << "," << y;  // the scene is uniform
        ASSERT_NEAR(ref2.at(x, y)[k], full.at(x, y)[k], 1e-5f) << x << "," << y;
        ASSERT_NEAR(ref4.at(x, y)[k], full.at(x, y)[k], 1e-5f) << x << "," << y;
      }
}

// A small triangle inside one block, between its corners, and a large face whose edge crosses
// blocks: neither may be lost. The meshes lie inside the cube, so the view is the same.
TEST(Refine, BlocksHoldingFaceEdgesAreCast) {
  Scene scene = uniform_cube();
  const Camera cam = filling_camera();
  const BoundingSphere b = scene.bounds();
  const View view = make_view(cam, b.center, b.radius_mm);
  // The world point on pixel position (px, py) at y = -7.5 mm, near the cube's front face (the view
  // looks along +y).
  auto at_pixel = [&](double px, double py) {
    const Ray r = view.ray(px, py);
    return glm::vec3(r.origin + r.dir * ((-7.5 - r.origin.y) / r.dir.y));
  };
  TriangleMesh small;
  // Inside block (20, 20): covers the centres of pixels 21..22 but no block corner.
  small.vertices = {at_pixel(21.2, 21.2), at_pixel(23.9, 21.2), at_pixel(21.2, 23.9)};
  small.triangles = {{0, 1, 2}};
  small.rgba = {0.1f, 0.2f, 1.f, 1.f};
  TriangleMesh edge;  // a half-plane's worth of the view, its edge slanting across blocks
  edge.vertices = {at_pixel(40.3, -10.0), at_pixel(47.7, 75.0), at_pixel(80.0, 75.0), at_pixel(80.0, -10.0)};
  edge.triangles = {{0, 1, 2}, {0, 2, 3}};
  edge.rgba = {0.f, 1.f, 0.f, 0.5f};
  scene.meshes = {small, edge};
  ASSERT_NEAR(scene.bounds().radius_mm, b.radius_mm, 1e-9);

  Image full, ref;
  const auto f = render(scene, cam, refined(0), full);
  const auto r = render(scene, cam, refined(4), ref);
  ASSERT_TRUE(f.ok() && r.ok());
  EXPECT_GT(r->rays_interpolated, 1000u);
  const glm::vec4 volume_only = full.at(2, 2);
  int differing = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool surface = std::abs(full.at(x, y).b - volume_only.b) > 1e-3f ||
                           std::abs(full.at(x, y).g - volume_only.g) > 1e-3f;
      if (!surface) continue;
      ++differing;
      // Every pixel a face changes is cast, and so is the rest of its 2 x 2 sub-block.
      const int bx = x / 2 * 2, by = y / 2 * 2;
      for (int yy = by; yy < by + 2; ++yy)
        for (int xx = bx; xx < bx + 2; ++xx)
          EXPECT_TRUE(same_bits(ref.at(xx, yy), full.at(xx, yy))) << xx << "," << yy << " near " << x << "," << y;
    }
  EXPECT_GE(differing, 4 + 64 * 16);  // the small triangle's pixels and the half-plane's
  EXPECT_GT(full.at(22, 22).b, 0.8f);  // the small triangle is there
  EXPECT_TRUE(same_bits(ref.at(22, 22), full.at(22, 22)));
}

// The demo (a CT phantom with an instrument mesh): the refined image is the same bits whatever
// the thread count and the tile size; every pixel that was not cast lies in a block of side 4,
// or a sub-block of side 2, whose corners agree within the tolerance.
TEST(Refine, DemoIsIndependentOfThreadsAndTilesAndCastsWhereCornersDiffer) {
  const Scene scene = make_demo_scene();
  Camera cam;
  cam.width = cam.height = 80;
  cam.azimuth_deg = 30.0;
  cam.elevation_deg = 15.0;
  RenderSettings s;
  s.refine_px = 4;
  s.threads = 1;
  Image one, two, tiles8, full;
  const auto a = render(scene, cam, s, one);
  s.threads = 2;
  const auto b = render(scene, cam, s, two);
  s.tile_px = 8;
  const auto c = render(scene, cam, s, tiles8);
  s.refine_px = 0;
  const auto f = render(scene, cam, s, full);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok() && f.ok());
  ASSERT_GT(f->faces, 0u);
  EXPECT_EQ(std::memcmp(one.pixels.data(), two.pixels.data(), one.pixels.size() * sizeof(glm::vec4)), 0);
  EXPECT_EQ(std::memcmp(one.pixels.data(), tiles8.pixels.data(), one.pixels.size() * sizeof(glm::vec4)), 0);
  EXPECT_EQ(a->rays_interpolated, b->rays_interpolated);
  EXPECT_GT(a->rays_interpolated, 0u);
  EXPECT_EQ(a->rays_skipped, f->rays_skipped);  // the same scene bounds get rays or interpolation
  const float tol = float(s.refine_tolerance_levels / 255.0);
  auto corners_agree = [&](int x, int y, int side) {
    if (x + side >= 80 || y + side >= 80) return false;
    for (int k = 0; k < 4; ++k) {
      const float v[4] = {full.at(x, y)[k], full.at(x + side, y)[k], full.at(x, y + side)[k],
                          full.at(x + side, y + side)[k]};
      if (*std::max_element(v, v + 4) - *std::min_element(v, v + 4) > tol) return false;
    }
    return true;
  };
  std::uint64_t not_cast = 0;
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 80; ++x) {
      if (same_bits(one.at(x, y), full.at(x, y))) continue;
      ++not_cast;
      EXPECT_TRUE(corners_agree(x / 4 * 4, y / 4 * 4, 4) || corners_agree(x / 2 * 2, y / 2 * 2, 2)) << x << "," << y;
    }
  EXPECT_LE(not_cast, a->rays_interpolated);
  EXPECT_GT(not_cast, 0u);
}

// Brute force and rects have no cheap list of a block's faces: with faces they cast every ray.
TEST(Refine, BruteAndRectsWithFacesCastEverything) {
  const Scene scene = make_demo_scene();
  Camera cam;
  cam.width = cam.height = 48;
  for (const SurfaceMethod m : {SurfaceMethod::brute, SurfaceMethod::rects}) {
    RenderSettings s;
    s.method = m;
    Image full, ref;
    const auto f = render(scene, cam, s, full);
    s.refine_px = 4;
    const auto r = render(scene, cam, s, ref);
    ASSERT_TRUE(f.ok() && r.ok());
    EXPECT_EQ(r->rays_interpolated, 0u);
    EXPECT_EQ(std::memcmp(full.pixels.data(), ref.pixels.data(), full.pixels.size() * sizeof(glm::vec4)), 0);
  }
}

TEST(Refine, SettingsAreChecked) {
  RenderSettings s;
  s.refine_px = 3;
  ASSERT_TRUE(s.validate().has_value());
  EXPECT_EQ(s.validate()->field, "refine_px");
  s.refine_px = 2;
  s.refine_tolerance_levels = -1.0;
  ASSERT_TRUE(s.validate().has_value());
  EXPECT_EQ(s.validate()->field, "refine_tolerance_levels");
}

// refine_tile on its own, with a cast function of the pixel position standing in for the caster.
struct CastCalls {
  std::vector<int> count;  // per pixel of a 16 x 16 viewport
  CastCalls() : count(256, 0) {}
};

template <class F>
Image refine_alone(F colour, int block, float tolerance, CastCalls& calls, RefineCounts& counts) {
  Image image(16, 16, glm::vec4(-1.f));
  std::vector<RefinePoint> storage;
  const BlockCorners corners = block_corners(storage, block, 16, 16);
  auto cast = [&](const int* xs, const int* ys, int n, RefinePoint* const* out) {
    for (int i = 0; i < n; ++i) {
      out[i]->rgba = colour(xs[i], ys[i]);
      out[i]->in_box = true;
      ++calls.count[std::size_t(ys[i] * 16 + xs[i])];
    }
  };
  const RefineCaster caster{cast, false, nullptr};
  const Tile tile{0, 0, 15, 15};
  const PixelRect bounds{0, 0, 15, 15};
  RefineScratch scratch;
  cast_block_corners(tile, corners, caster, image, counts);
  refine_tile(tile, bounds, corners, tolerance, caster, scratch, image, counts);
  return image;
}

TEST(RefineTile, LinearRampIsInterpolatedExactlyAndEveryPixelWrittenOnce) {
  // Half an 8-bit level a pixel: a 4-block's corners differ by 2 levels, within 3.
  auto ramp = [](int x, int y) { return glm::vec4(0.5f * float(x) / 255.f, 0.5f * float(y) / 255.f, 0.25f, 1.f); };
  CastCalls calls;
  RefineCounts counts;
  const Image image = refine_alone(ramp, 4, 3.f / 255.f, calls, counts);
  // Blocks need their far corner inside the bounds (x + 4 <= 15): x, y in {0, 4, 8}: 9 blocks of
  // 16 pixels, each with its own corner cast: 9 x 15 interpolated; the other 121 pixels cast.
  EXPECT_EQ(counts.rays_interpolated, 135u);
  EXPECT_EQ(counts.pixels_cast, 121u);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const bool in_block = x < 12 && y < 12;
      const bool corner = x % 4 == 0 && y % 4 == 0;
      EXPECT_EQ(calls.count[std::size_t(y * 16 + x)], in_block && !corner ? 0 : 1) << x << "," << y;
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(image.at(x, y)[k], ramp(x, y)[k], 1e-7f) << x << "," << y;
    }
}

TEST(RefineTile, AnEdgeInsideABlockSplitsItAndItsPixelsAreCast) {
  // A step from 0 to 1 between columns 5 and 6: the blocks at x = 4 hold it.
  auto step = [](int x, int) { return x >= 6 ? glm::vec4(1.f) : glm::vec4(0.f, 0.f, 0.f, 1.f); };
  CastCalls calls;
  RefineCounts counts;
  const Image image = refine_alone(step, 4, 3.f / 255.f, calls, counts);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) EXPECT_EQ(image.at(x, y), step(x, y)) << x << "," << y;
  // Each of the 3 blocks at x = 4 splits in four 2-blocks: those at x = 4 (corners 4 and 6)
  // straddle the step and cast their 3 other pixels; those at x = 6 agree and are interpolated.
  // The 6 blocks left and right of them: 15 interpolated each.
  EXPECT_EQ(counts.rays_interpolated, 6u * 15u + 3u * 2u * 3u);
  EXPECT_EQ(counts.pixels_cast + counts.rays_interpolated, 256u);
}

TEST(RefineTile, CornersAgreeOnlyWithinToleranceAndTheSameBoxSide) {
  RefinePoint a, b, c, d;
  a.rgba = b.rgba = c.rgba = d.rgba = glm::vec4(0.5f);
  a.in_box = b.in_box = c.in_box = d.in_box = true;
  const RefinePoint* corners[4] = {&a, &b, &c, &d};
  EXPECT_TRUE(corners_agree(corners, 0.f));
  d.rgba.w = 0.5f + 0.01f;
  EXPECT_FALSE(corners_agree(corners, 0.009f));
  EXPECT_TRUE(corners_agree(corners, 0.011f));
  d.in_box = false;
  EXPECT_FALSE(corners_agree(corners, 1.f));
  d.in_box = true;
  d.rgba.x = std::nanf("");
  EXPECT_FALSE(corners_agree(corners, 1.f));  // NaN never agrees
}

}  // namespace
}  // namespace rvx
