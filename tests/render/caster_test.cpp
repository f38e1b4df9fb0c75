#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>

#include "render/caster.h"
#include "scene/demo_scene.h"
#include "test_support.h"

namespace rvx {
namespace {

Camera demo_camera(int size) {
  Camera cam;
  cam.width = cam.height = size;
  cam.azimuth_deg = 30.0;
  cam.elevation_deg = 15.0;
  return cam;
}

// RMSE over the RGB channels of two images of one size (linear values, not 8-bit).
double rgb_rmse(const Image& a, const Image& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) sum += std::pow(double(a.pixels[i][c]) - double(b.pixels[i][c]), 2.0);
  return std::sqrt(sum / double(3 * a.pixels.size()));
}

TEST(Caster, ImageDoesNotDependOnThreadCount) {
  const Scene scene = make_demo_scene();
  const Camera cam = demo_camera(96);
  Image one, two, four;
  RenderSettings s;
  s.tile_px = 8;
  s.threads = 1;
  auto a = render(scene, cam, s, one);
  s.threads = 2;
  auto b = render(scene, cam, s, two);
  s.threads = 4;
  auto c = render(scene, cam, s, four);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(one.pixels.size(), two.pixels.size());
  EXPECT_EQ(std::memcmp(one.pixels.data(), two.pixels.data(), one.pixels.size() * sizeof(glm::vec4)), 0);
  EXPECT_EQ(std::memcmp(one.pixels.data(), four.pixels.data(), one.pixels.size() * sizeof(glm::vec4)), 0);
  EXPECT_EQ(a->samples, c->samples);
  EXPECT_EQ(a->intercepted_faces, c->intercepted_faces);
}

// 8- and 16-bit volumes composite through a four-lane path (compositor.h); the same voxel
// values as floats take the scalar one. The images must agree bit for bit, with and without
// empty-space skipping, with a mesh splitting segments and early termination cutting rays short.
void expect_renders_as_float_copy(const Scene& scene, const std::string& what,
                                  SegmentClassification classify = SegmentClassification::point) {
  Scene as_float = scene;
  as_float.volume->voxels = std::visit(
      [](const auto& v) { return VoxelStorage(std::vector<float>(v.begin(), v.end())); }, scene.volume->voxels);
  for (const bool ess : {true, false})
    for (const double azimuth : {0.0, 37.0, 120.0}) {
      Camera cam = demo_camera(72);
      cam.azimuth_deg = azimuth;
      RenderSettings s;
      s.empty_space_skipping = ess;
      s.classify = classify;
      Image a, b;
      auto sa = render(scene, cam, s, a);
      auto sb = render(as_float, cam, s, b);
      ASSERT_TRUE(sa.ok() && sb.ok());
      EXPECT_GT(sa->samples, 10000u);
      EXPECT_GT(sa->intercepted_faces, 0u);
      EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)), 0)
          << what << " ess " << ess << " azimuth " << azimuth;
      EXPECT_EQ(sa->samples + sa->samples_skipped, sb->samples + sb->samples_skipped);
    }
}

TEST(Caster, IntegerVolumesRenderAsTheirFloatCopies) {
  const Scene ct = make_demo_scene();  // int16 HU
  ASSERT_TRUE(std::holds_alternative<std::vector<std::int16_t>>(ct.volume->voxels));
  expect_renders_as_float_copy(ct, "int16");
  const auto& hu = std::get<std::vector<std::int16_t>>(ct.volume->voxels);
  Scene u16 = ct;
  std::vector<std::uint16_t> shifted(hu.size());
  for (std::size_t i = 0; i < hu.size(); ++i) shifted[i] = std::uint16_t(int(hu[i]) + 1024);
  u16.volume->voxels = shifted;
  for (auto& p : u16.transfer_function.points) p.value += 1024.0;
  expect_renders_as_float_copy(u16, "uint16");
  Scene u8 = ct;
  std::vector<std::uint8_t> bytes(hu.size());
  for (std::size_t i = 0; i < hu.size(); ++i) bytes[i] = std::uint8_t(std::clamp((int(hu[i]) + 1024) / 12, 0, 255));
  u8.volume->voxels = bytes;
  u8.transfer_function.points = {{80.0, {0, 0, 0, 0}}, {95.0, {0.9f, 0.6f, 0.5f, 0.05f}},
                                 {110.0, {1, 0.8f, 0.7f, 0.3f}}, {200.0, {1, 1, 1, 0.9f}}};
  expect_renders_as_float_copy(u8, "uint8");
}

// Adaptive classification's four-lane path (its samples four at a time, the no-bend batches
// composited as the point run composites them, the refined values of a bend in the lanes of
// interpolate4) against the scalar path the same values take as floats: bit for bit, and the
// same sample counts, on the demo's table (bends at every skull crossing) and on ct-bone (skips
// ending at the shells).
TEST(Caster, AdaptiveIntegerVolumesRenderAsTheirFloatCopies) {
  Scene ct = make_demo_scene();
  expect_renders_as_float_copy(ct, "adaptive int16", SegmentClassification::adaptive);
  ct.transfer_function = *preset_transfer_function("ct-bone", -1000.0, 1000.0);
  expect_renders_as_float_copy(ct, "adaptive int16 ct-bone", SegmentClassification::adaptive);
}

// The compositor's fast paths (runs in registers, four lanes for 8- and 16-bit voxels, lighting
// inside the runs) against its reference path (every sample one at a time through the general
// step): bitwise the same image for every voxel type, shaded and flat, with and without
// empty-space skipping, with the demo's instrument splitting segments and early termination.
TEST(Caster, FastCompositingIsBitwiseTheReferencePath) {
  const Scene ct = make_demo_scene();
  const auto& hu = std::get<std::vector<std::int16_t>>(ct.volume->voxels);
  std::vector<std::pair<std::string, Scene>> scenes = {{"int16", ct}};
  Scene u16 = ct;
  u16.volume->voxels = std::vector<std::uint16_t>(hu.size());
  for (std::size_t i = 0; i < hu.size(); ++i) std::get<2>(u16.volume->voxels)[i] = std::uint16_t(int(hu[i]) + 1024);
  for (auto& p : u16.transfer_function.points) p.value += 1024.0;
  scenes.push_back({"uint16", u16});
  Scene u8 = ct;
  u8.volume->voxels = std::vector<std::uint8_t>(hu.size());
  for (std::size_t i = 0; i < hu.size(); ++i)
    std::get<0>(u8.volume->voxels)[i] = std::uint8_t(std::clamp((int(hu[i]) + 1024) / 12, 0, 255));
  u8.transfer_function.points = {{80.0, {0, 0, 0, 0}}, {95.0, {0.9f, 0.6f, 0.5f, 0.05f}},
                                 {110.0, {1, 0.8f, 0.7f, 0.3f}}, {200.0, {1, 1, 1, 0.9f}}};
  scenes.push_back({"uint8", u8});
  Scene f32 = ct;
  f32.volume->voxels = std::vector<float>(hu.begin(), hu.end());
  for (auto& v : std::get<3>(f32.volume->voxels)) v += 0.25f;  // not whole numbers: a float volume
  scenes.push_back({"float", f32});
  int compared = 0;
  for (const auto& [what, scene] : scenes)
    for (const bool shading : {false, true})
      for (const bool ess : {true, false})
        for (const double azimuth : {0.0, 37.0}) {
          Camera cam = demo_camera(64);
          cam.azimuth_deg = azimuth;
          RenderSettings s;
          s.classify = SegmentClassification::point;  // the reference path is point sampling
          s.shading = shading;
          s.empty_space_skipping = ess;
          Image fast, reference;
          ASSERT_TRUE(render(scene, cam, s, fast).ok());
          s.reference_compositing = true;
          auto st = render(scene, cam, s, reference);
          ASSERT_TRUE(st.ok());
          EXPECT_GT(st->samples, 10000u);
          EXPECT_EQ(std::memcmp(fast.pixels.data(), reference.pixels.data(), fast.pixels.size() * sizeof(glm::vec4)), 0)
              << what << " shading " << shading << " ess " << ess << " azimuth " << azimuth;
          ++compared;
        }
  EXPECT_EQ(compared, 32);
}

TEST(Caster, EveryPixelIsARayOrSkipped) {
  const Scene scene = make_demo_scene();
  Image image;
  auto st = render(scene, demo_camera(64), {}, image);
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->rays + st->rays_skipped, 64u * 64u);
  EXPECT_GT(st->rays_skipped, 0u);  // the corners are outside the head's projected box
  EXPECT_GT(st->intercepted_faces, 0u);
  // A skipped pixel is background; the corner (0, 0) lies outside the projected bounds.
  EXPECT_EQ(image.at(0, 0), glm::vec4(scene.background, 0.f));
}

TEST(Caster, SurfaceMethodsAgreeOnDemo) {
  const Scene scene = make_demo_scene();
  const Camera cam = demo_camera(80);
  Image ref;
  RenderSettings s;
  s.method = SurfaceMethod::brute;
  auto brute = render(scene, cam, s, ref);
  ASSERT_TRUE(brute.ok());
  for (SurfaceMethod m : {SurfaceMethod::rects, SurfaceMethod::grid}) {
    Image img;
    s.method = m;
    auto st = render(scene, cam, s, img);
    ASSERT_TRUE(st.ok());
    EXPECT_EQ(std::memcmp(ref.pixels.data(), img.pixels.data(), ref.pixels.size() * sizeof(glm::vec4)), 0)
        << to_string(m);
    EXPECT_EQ(st->intercepted_faces, brute->intercepted_faces) << to_string(m);
    EXPECT_LT(st->ray_face_tests, brute->ray_face_tests) << to_string(m);
  }
  EXPECT_EQ(brute->ray_face_tests, brute->rays * brute->faces);
}

TEST(Caster, BackgroundShowsThroughWhatIsNotOpaque) {
  Scene scene = make_demo_scene();
  Image black, grey;
  ASSERT_TRUE(render(scene, demo_camera(48), {}, black).ok());
  scene.background = {0.2f, 0.4f, 0.6f};
  ASSERT_TRUE(render(scene, demo_camera(48), {}, grey).ok());
  // Every pixel: final = C + (1 - A) * background, with the same C and A as over black.
  for (std::size_t i = 0; i < black.pixels.size(); ++i) {
    const float a = black.pixels[i].a;
    EXPECT_FLOAT_EQ(grey.pixels[i].a, a);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(grey.pixels[i][c], black.pixels[i][c] + (1.f - a) * scene.background[c], 1e-6f);
  }
  EXPECT_EQ(grey.at(0, 0), glm::vec4(scene.background, 0.f));
}

TEST(Caster, CancelledFrameReturnsError) {
  const Scene scene = make_demo_scene();
  std::atomic<bool> cancel{true};
  RenderSettings s;
  s.cancel = &cancel;
  Image image;
  auto st = render(scene, demo_camera(64), s, image);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("cancel"), std::string::npos);
}

TEST(Caster, TilesStartFromTheCentre) {
  const Scene scene = make_demo_scene();
  std::vector<Tile> order;
  std::mutex m;
  RenderSettings s;
  s.threads = 1;
  s.tile_px = 8;
  s.on_tile = [&](const Tile& t) {
    std::lock_guard<std::mutex> lock(m);
    order.push_back(t);
  };
  Image image;
  ASSERT_TRUE(render(scene, demo_camera(64), s, image).ok());
  ASSERT_GT(order.size(), 4u);
  auto dist2 = [](const Tile& t) {
    const double dx = 0.5 * (t.x0 + t.x1 + 1) - 32.0, dy = 0.5 * (t.y0 + t.y1 + 1) - 32.0;
    return dx * dx + dy * dy;
  };
  for (std::size_t i = 1; i < order.size(); ++i) EXPECT_LE(dist2(order[i - 1]), dist2(order[i]));
}

// The 64x64 demo view rendered with `s` on 2 threads with empty-space skipping, and without it on
// 2 and on 1 thread: the three images bitwise equal.
void expect_exact_across_ess_and_threads(const Scene& scene, RenderSettings s, const std::string& what) {
  s.tile_px = 8;
  Image with_ess, without_ess, one_thread;
  s.threads = 2;
  ASSERT_TRUE(render(scene, demo_camera(64), s, with_ess).ok());
  s.empty_space_skipping = false;
  ASSERT_TRUE(render(scene, demo_camera(64), s, without_ess).ok());
  s.threads = 1;
  ASSERT_TRUE(render(scene, demo_camera(64), s, one_thread).ok());
  const std::size_t bytes = with_ess.pixels.size() * sizeof(glm::vec4);
  EXPECT_EQ(std::memcmp(with_ess.pixels.data(), without_ess.pixels.data(), bytes), 0) << what;
  EXPECT_EQ(std::memcmp(one_thread.pixels.data(), without_ess.pixels.data(), bytes), 0) << what;
}

// Pre-integrated classification and the per-pixel jitter keep the caster's guarantees: the image
// is bitwise the same with and without empty-space skipping and whatever the thread count.
TEST(Caster, PreintegratedAndJitteredFramesAreExact) {
  const Scene scene = make_demo_scene();
  for (const auto classify : {SegmentClassification::point, SegmentClassification::preintegrated,
                              SegmentClassification::adaptive})
    for (const bool jitter : {false, true})
      for (const bool shading : {false, true}) {
        RenderSettings s;
        s.classify = classify;
        s.jitter = jitter;
        s.shading = shading;
        expect_exact_across_ess_and_threads(scene, s,
            std::string(to_string(classify)) + (jitter ? " jitter" : "") + (shading ? " shading" : ""));
      }
}

// Adaptive classification where skipping matters most: ct-bone on the demo leaves the brain and
// scalp transparent, so skips end right at the bone shells, whose ramps the adaptive pairs
// pre-integrate. Bitwise the image without skipping, for any thread count, beams tinting or not.
TEST(Caster, AdaptiveSkipsExactlyNextToShells) {
  Scene scene = make_demo_scene();
  scene.transfer_function = *preset_transfer_function("ct-bone", -1000.0, 1000.0);
  for (const bool shading : {false, true}) {
    RenderSettings s;
    s.classify = SegmentClassification::adaptive;
    s.shading = shading;
    expect_exact_across_ess_and_threads(scene, s, shading ? "shading" : "flat");
  }
}

// Adaptive classification at every step from 1/16 to 4 voxels (1.6 mm on the demo), jittered,
// from several views: bitwise the image without skipping, and every sample either classified or
// counted as skipped. At coarse steps a ray's phase-shortened first segment often lies in an empty
// brick and skips whole bricks (through the general step); the adaptive run after it must still
// pair the skip's last sample with the next one, as the march without skipping pairs them.
TEST(Caster, AdaptiveIsExactWithSkippingAtEveryStep) {
  const Scene scene = make_demo_scene();
  const double voxel_mm = 1.6;
  int frames = 0;
  for (const double step_voxels : {1.0 / 16.0, 0.25, 0.5, 1.0, 1.25, 2.0, 3.0, 4.0})
    for (const double azimuth : {30.0, 115.0, 250.0}) {
      Camera cam = demo_camera(48);
      cam.azimuth_deg = azimuth;
      cam.elevation_deg = azimuth > 100.0 ? -20.0 : 15.0;
      RenderSettings s;
      s.classify = SegmentClassification::adaptive;
      s.step_mm = step_voxels * voxel_mm;
      s.ert_threshold = azimuth > 200.0 ? 0.99 : 1.0;
      Image with_ess, without_ess;
      const auto a = render(scene, cam, s, with_ess);
      s.empty_space_skipping = false;
      const auto b = render(scene, cam, s, without_ess);
      ASSERT_TRUE(a.ok() && b.ok());
      const std::string what = "step " + std::to_string(step_voxels) + " voxels, azimuth " + std::to_string(azimuth);
      EXPECT_GT(a->samples_skipped, 0u) << what;
      EXPECT_EQ(a->samples + a->samples_skipped, b->samples) << what;
      EXPECT_EQ(std::memcmp(with_ess.pixels.data(), without_ess.pixels.data(), with_ess.pixels.size() * sizeof(glm::vec4)), 0)
          << what;
      ++frames;
    }
  EXPECT_EQ(frames, 24);
}

// Where no two neighbouring samples lie on different pieces of the table (one linear piece over
// every value: two control points spanning the volume's range), adaptive is the point image bit
// for bit; with the demo's narrow band it is closer to the fine reference than point samples.
TEST(Caster, AdaptiveIsPointWhereTheTableIsLinearAndCatchesBands) {
  Scene scene = make_demo_scene();
  scene.meshes.clear();
  const Scene banded = scene;
  scene.transfer_function.points = {{-2000.0, {0.2f, 0.3f, 0.4f, 0.f}}, {2000.0, {1.f, 0.9f, 0.8f, 0.02f}}};
  RenderSettings s;
  s.step_mm = 0.8;
  Image point, adaptive;
  ASSERT_TRUE(render(scene, demo_camera(48), s, point).ok());
  s.classify = SegmentClassification::adaptive;
  ASSERT_TRUE(render(scene, demo_camera(48), s, adaptive).ok());
  EXPECT_EQ(std::memcmp(point.pixels.data(), adaptive.pixels.data(), point.pixels.size() * sizeof(glm::vec4)), 0);

  RenderSettings r;
  r.step_mm = 0.1;
  r.ert_threshold = 1.0;
  Image reference, p_img, a_img;
  ASSERT_TRUE(render(banded, demo_camera(48), r, reference).ok());
  s.classify = SegmentClassification::point;
  ASSERT_TRUE(render(banded, demo_camera(48), s, p_img).ok());
  s.classify = SegmentClassification::adaptive;
  ASSERT_TRUE(render(banded, demo_camera(48), s, a_img).ok());
  EXPECT_LT(rgb_rmse(a_img, reference), 0.5 * rgb_rmse(p_img, reference));
}

// One linear piece, but an opacity that changes by far more than kAdaptiveOpacityChange per step
// between neighbouring samples at the skull: adaptive refines there (not the point image) and
// lands closer to the fine reference than point samples (which are already second-order
// accurate on a linear table).
TEST(Caster, AdaptiveRefinesWhereTheOpacityChangesFast) {
  Scene scene = make_demo_scene();
  scene.meshes.clear();
  scene.transfer_function.points = {{0.0, {0.9f, 0.8f, 0.7f, 0.f}}, {1000.0, {1.f, 1.f, 1.f, 0.6f}}};
  RenderSettings r;
  r.step_mm = 0.1;
  r.ert_threshold = 1.0;
  RenderSettings s;
  s.step_mm = 2.4;
  Image reference, point, adaptive;
  ASSERT_TRUE(render(scene, demo_camera(48), r, reference).ok());
  ASSERT_TRUE(render(scene, demo_camera(48), s, point).ok());
  s.classify = SegmentClassification::adaptive;
  ASSERT_TRUE(render(scene, demo_camera(48), s, adaptive).ok());
  EXPECT_LT(rgb_rmse(adaptive, reference), 0.75 * rgb_rmse(point, reference));  // measured 0.60
}

// The default step and classification: for a table with a band narrower than a tenth of its
// span (the demo's 90-190 HU band in a -1000..1000 table) `auto` is adaptive at 1 voxel (point
// samples would take a quarter voxel), elsewhere point at half a voxel; the bands measured
// exactly; labels keep point samples.
TEST(Caster, DefaultStepFollowsTheNarrowestBand) {
  const TransferFunction demo = make_demo_transfer_function();
  EXPECT_DOUBLE_EQ(narrowest_band(demo), 100.0);  // 90 -> 190 HU (the skin band -400 -> 90 is wider)
  EXPECT_DOUBLE_EQ(default_step_voxels(demo), 0.25);
  EXPECT_DOUBLE_EQ(default_step_voxels(demo, SegmentClassification::adaptive), 1.0);
  const TransferFunction bone = *preset_transfer_function("ct-bone", -1000.0, 1000.0);
  EXPECT_EQ(narrowest_band(bone), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(default_step_voxels(bone), 0.5);
  EXPECT_DOUBLE_EQ(default_step_voxels(bone, SegmentClassification::adaptive), 0.5);
  Scene scene = make_demo_scene();
  const RenderSettings defaults;
  EXPECT_EQ(defaults.classify, SegmentClassification::automatic);
  EXPECT_EQ(effective_classification(scene, defaults), SegmentClassification::adaptive);
  EXPECT_DOUBLE_EQ(effective_step_mm(scene, defaults), 1.6);
  RenderSettings point;
  point.classify = SegmentClassification::point;
  EXPECT_EQ(effective_classification(scene, point), SegmentClassification::point);
  EXPECT_DOUBLE_EQ(effective_step_mm(scene, point), 0.25 * 1.6);
  Scene boned = scene;
  boned.transfer_function = bone;
  EXPECT_EQ(effective_classification(boned, defaults), SegmentClassification::point);
  EXPECT_DOUBLE_EQ(effective_step_mm(boned, defaults), 0.5 * 1.6);
}

// A float volume may hold NaN and infinities (readers keep them): the classification reads
// them as the table's first entry (NaN) or its ends (+-Inf), never outside the table, and no
// pixel becomes NaN, with or without shading and skipping.
TEST(Caster, NonFiniteVoxelsGiveFinitePixels) {
  Scene scene = make_demo_scene();
  auto& shorts = std::get<std::vector<std::int16_t>>(scene.volume->voxels);
  std::vector<float> voxels(shorts.begin(), shorts.end());
  const float bad[3] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                        -std::numeric_limits<float>::infinity()};
  for (std::size_t i = 0; i < voxels.size(); i += 53) voxels[i] = bad[(i / 53) % 3];
  scene.volume->voxels = std::move(voxels);
  for (const bool shading : {false, true})
    for (const bool ess : {false, true})
      for (const auto classify : {SegmentClassification::point, SegmentClassification::adaptive}) {
      RenderSettings s;
      s.shading = shading;
      s.empty_space_skipping = ess;
      s.classify = classify;
      Image img;
      ASSERT_TRUE(render(scene, demo_camera(48), s, img).ok());
      std::size_t bad_pixels = 0, lit = 0;
      for (const auto& p : img.pixels) {
        bad_pixels += !(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a));
        lit += p.a > 0.1f;
      }
      EXPECT_EQ(bad_pixels, 0u) << "shading " << shading << " ess " << ess << " " << to_string(classify);
      EXPECT_GT(lit, 500u);  // the head is still there
    }
}

TEST(Caster, RejectsBadScenes) {
  Scene scene = make_demo_scene();
  scene.meshes[0].triangles.push_back({0, 1, 999999});
  Image image;
  auto st = render(scene, demo_camera(16), {}, image);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("instrument"), std::string::npos);
  Scene empty_volume = make_demo_scene();
  empty_volume.volume->geometry.dims = {0, 0, 0};
  EXPECT_FALSE(render(empty_volume, demo_camera(16), {}, image).ok());
}

// The demo at 256 x 256 against its committed baseline. Regenerate (after checking the new
// image by eye) with: RVX_UPDATE_GOLDEN=1 ctest -R Golden
TEST(Golden, DemoScene) {
  const Scene scene = make_demo_scene();
  Camera cam;
  cam.width = cam.height = 256;
  Image image;
  ASSERT_TRUE(render(scene, cam, {}, image).ok());
  expect_matches_golden(image, "demo_256.png");
}

TEST(Golden, DemoSceneTurned) {
  const Scene scene = make_demo_scene();
  Image image;
  ASSERT_TRUE(render(scene, demo_camera(256), {}, image).ok());
  expect_matches_golden(image, "demo_256_az30_el15.png");
}

}  // namespace
}  // namespace rvx
