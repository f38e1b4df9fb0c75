// Empty-space skipping leaves the image bitwise identical; early ray termination changes a
// pixel by at most 1 - threshold; the bricks are rebuilt when (and only when) the classification's
// transparency changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <cstring>
#include <initializer_list>
#include <limits>
#include <type_traits>

#include "render/caster.h"
#include "render/frame_cache.h"
#include "render/volume/empty_space.h"
#include "render/volume/occupied_depth.h"
#include "scene/demo_scene.h"
#include "render/test_scenes.h"
#include "test_support.h"

namespace rvx {
namespace {

bool bitwise_equal(const Image& a, const Image& b) {
  return a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)) == 0;
}

struct Pair {
  Image on, off;
  RenderStats on_stats, off_stats;
};

Pair render_both(const Scene& scene, const Camera& cam, RenderSettings rs) {
  Pair p;
  rs.empty_space_skipping = true;
  auto a = render(scene, cam, rs, p.on);
  rs.empty_space_skipping = false;
  auto b = render(scene, cam, rs, p.off);
  EXPECT_TRUE(a.ok() && b.ok());
  if (a.ok()) p.on_stats = *a;
  if (b.ok()) p.off_stats = *b;
  return p;
}

Camera square_view(Projection projection, double azimuth_deg, double elevation_deg, int size) {
  Camera cam;
  cam.width = cam.height = size;
  cam.projection = projection;
  cam.azimuth_deg = azimuth_deg;
  cam.elevation_deg = elevation_deg;
  return cam;
}

TEST(EmptySpace, DemoSceneBitwiseIdenticalAcrossViewsStepsAndModes) {
  const Scene scene = make_demo_scene();
  int checked = 0;
  for (auto proj : {Projection::parallel, Projection::perspective})
    for (double az : {0.0, 37.0, 200.0})
      for (double el : {0.0, -60.0})
        for (double step : {0.0, 0.37, 2.1})
          for (bool oc : {true, false}) {
            const Camera cam = square_view(proj, az, el, 40);
            RenderSettings rs;
            rs.step_mm = step;
            rs.opacity_correction = oc;
            const Pair p = render_both(scene, cam, rs);
            SCOPED_TRACE("az " + std::to_string(az) + " el " + std::to_string(el) + " step " + std::to_string(step));
            EXPECT_TRUE(bitwise_equal(p.on, p.off));
            EXPECT_EQ(p.on_stats.samples + p.on_stats.samples_skipped, p.off_stats.samples);
            EXPECT_GT(p.on_stats.samples_skipped, 0u);
            EXPECT_EQ(p.off_stats.samples_skipped, 0u);
            EXPECT_EQ(p.on_stats.rays_terminated_early, p.off_stats.rays_terminated_early);
            ++checked;
          }
  EXPECT_EQ(checked, 72);
}

// A CT-like int16 volume on an anisotropic grid: thin shells of "bone" in air and in a
// transparent interior, so rays take long jumps through empty cubes and land right behind their
// exits. Every jump must pass over opacity-0 samples only, whatever the view, step and phase.
TEST(EmptySpace, ShellsInt16BitwiseIdenticalAcrossViewsAndSteps) {
  Scene scene;
  Volume v;
  v.geometry.dims = {70, 64, 45};
  v.geometry.spacing_mm = {0.45, 0.45, 0.7};
  std::vector<std::int16_t> voxels(v.geometry.voxel_count());
  for (int k = 0; k < v.geometry.dims.z; ++k)
    for (int j = 0; j < v.geometry.dims.y; ++j)
      for (int i = 0; i < v.geometry.dims.x; ++i) {
        const double x = (i - 35) * 0.45, y = (j - 30) * 0.45, z = (k - 22) * 0.7;
        const double r = std::sqrt(x * x + y * y + z * z);
        const bool shell = std::abs(r - 12.0) < 0.8 || std::abs(r - 6.0) < 0.5;
        voxels[v.geometry.linear_index(i, j, k)] = std::int16_t(shell ? 1500 : r < 12.0 ? 40 : -1000);
      }
  v.voxels = voxels;
  scene.volume = v;
  scene.transfer_function.points = {{200.0, {1.f, 1.f, 1.f, 0.f}}, {1000.0, {1.f, 0.9f, 0.8f, 0.3f}}};
  int checked = 0;
  for (double az : {0.0, 30.0, 123.0})
    for (double el : {10.0, -47.0})
      for (double step : {0.13, 0.5, 1.7}) {
        Camera cam;
        cam.width = cam.height = 48;
        cam.azimuth_deg = az;
        cam.elevation_deg = el;
        RenderSettings rs;
        rs.step_mm = step;
        const Pair p = render_both(scene, cam, rs);
        SCOPED_TRACE("az " + std::to_string(az) + " el " + std::to_string(el) + " step " + std::to_string(step));
        EXPECT_TRUE(bitwise_equal(p.on, p.off));
        EXPECT_EQ(p.on_stats.samples + p.on_stats.samples_skipped, p.off_stats.samples);
        EXPECT_GT(p.on_stats.samples_skipped, p.on_stats.samples);
        ++checked;
      }
  EXPECT_EQ(checked, 18);
}

TEST(EmptySpace, SegmentedSceneBitwiseIdentical) {
  Scene scene;
  scene.volume = testing::field_volume(40, [](const glm::dvec3& p) { return float(50.0 + p.x); });
  scene.transfer_function = testing::inside_table(0.1f);
  LabelVolume labels;
  labels.geometry = scene.volume->geometry;
  labels.labels.resize(labels.geometry.voxel_count());
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        const glm::dvec3 p = labels.geometry.index_to_world({double(i), double(j), double(k)});
        labels.labels[labels.geometry.linear_index(i, j, k)] =
            glm::length(p - glm::dvec3(4, 0, 0)) < 9 ? 1 : glm::length(p + glm::dvec3(6, 2, 0)) < 7 ? 2 : 0;
      }
  labels.table.labels = {{1, "a", {1.f, 0.f, 0.f, 0.2f}, true, std::nullopt, false},
                         {2, "b", {0.f, 1.f, 0.f, 0.5f}, true, std::nullopt, true}};
  scene.labels = labels;
  Camera cam;
  cam.width = cam.height = 48;
  cam.azimuth_deg = 33;
  cam.elevation_deg = 21;
  const Pair p = render_both(scene, cam, RenderSettings{});
  EXPECT_TRUE(bitwise_equal(p.on, p.off));
  EXPECT_GT(p.on_stats.samples_skipped, p.on_stats.samples);  // most of the box is hidden label 0
  EXPECT_EQ(p.on_stats.samples + p.on_stats.samples_skipped, p.off_stats.samples);
}

// A square view rendering through one kept FrameCache, as an application's view does.
struct CachedView {
  FrameCache frame_cache;
  RenderSettings rs;
  Camera cam;
  explicit CachedView(int size) {
    rs.cache = &frame_cache;
    cam.width = cam.height = size;
  }
};

// Another volume in the same buffer (same address, same dims: what a freed and reallocated one
// can look like) must not reuse the old bricks; the image equals a fresh one.
TEST(EmptySpace, CacheNoticesNewContentsAtTheSameAddress) {
  Scene scene = make_demo_scene();
  CachedView view(40);
  FrameCache& frame_cache = view.frame_cache;
  const RenderSettings& rs = view.rs;
  const Camera& cam = view.cam;
  Image img;
  ASSERT_TRUE(render(scene, cam, rs, img).ok());
  auto& hu = std::get<std::vector<std::int16_t>>(scene.volume->voxels);
  const void* address = hu.data();
  // Turn the head upside down in place (reversed voxel order): the same values, elsewhere (the
  // phantom is left-right symmetric, not top-bottom).
  std::reverse(hu.begin(), hu.end());
  ASSERT_EQ(address, static_cast<const void*>(hu.data()));
  Image cached, fresh;
  ASSERT_TRUE(render(scene, cam, rs, cached).ok());
  EXPECT_EQ(frame_cache.brick_builds(), 2);
  ASSERT_TRUE(render(scene, cam, RenderSettings{}, fresh).ok());
  EXPECT_EQ(std::memcmp(cached.pixels.data(), fresh.pixels.data(), cached.pixels.size() * sizeof(glm::vec4)), 0);
  // An explicit invalidate() rebuilds too.
  frame_cache.invalidate_volume();
  ASSERT_TRUE(render(scene, cam, rs, cached).ok());
  EXPECT_EQ(frame_cache.brick_builds(), 3);
}

TEST(EmptySpace, CacheRebuildsMapOnlyWhenTransparencyChanges) {
  const Scene scene = make_demo_scene();
  CachedView view(24);
  const FrameCache& cache = view.frame_cache;
  const RenderSettings& rs = view.rs;
  const Camera& cam = view.cam;
  Image img;
  ASSERT_TRUE(render(scene, cam, rs, img).ok());
  ASSERT_TRUE(render(scene, cam, rs, img).ok());
  EXPECT_EQ(cache.brick_builds(), 1);
  EXPECT_EQ(cache.occupancy_builds(), 1);

  Scene recoloured = scene;  // a copy of the voxels: new bricks, and a map for them
  recoloured.transfer_function.points[5].rgba.r = 0.1f;
  ASSERT_TRUE(render(recoloured, cam, rs, img).ok());
  EXPECT_EQ(cache.brick_builds(), 2);
  EXPECT_EQ(cache.occupancy_builds(), 2);
  ASSERT_TRUE(render(recoloured, cam, rs, img).ok());  // colour only changed: nothing rebuilt
  EXPECT_EQ(cache.occupancy_builds(), 2);
  recoloured.transfer_function.points[1].rgba.r = 0.5f;
  ASSERT_TRUE(render(recoloured, cam, rs, img).ok());
  EXPECT_EQ(cache.occupancy_builds(), 2);
  // Making air visible changes which bricks are empty: the map is rebuilt, the bricks are not.
  recoloured.transfer_function.points[0].rgba.a = 0.01f;
  RenderStats st = *render(recoloured, cam, rs, img);
  EXPECT_EQ(cache.brick_builds(), 2);
  EXPECT_EQ(cache.occupancy_builds(), 3);
  Image off;
  RenderSettings no = rs;
  no.empty_space_skipping = false;
  ASSERT_TRUE(render(recoloured, cam, no, off).ok());
  EXPECT_TRUE(bitwise_equal(img, off));
  EXPECT_EQ(st.samples_skipped, 0u);  // nothing is empty any more
}

TEST(EmptySpace, BricksHoldTheRangeOfTheVoxelsTheirCellsTouch) {
  Volume v;
  constexpr int B = kBrickCells;
  v.geometry.dims = {2 * B + 1, B + 1, 3};  // 2 x 1 x 1 bricks of B cells
  std::vector<std::int16_t> voxels(v.geometry.voxel_count(), 0);
  voxels[v.geometry.linear_index(B, B / 2, 1)] = 500;  // shared by both bricks (last voxel of brick 0)
  voxels[v.geometry.linear_index(2 * B, 0, 0)] = -7;   // only brick 1
  v.voxels = voxels;
  const MinMaxBricks b = build_minmax_bricks(v, nullptr);
  ASSERT_EQ(b.count, glm::ivec3(2, 1, 1));
  EXPECT_EQ(b.lo_at(0), 0.f);
  EXPECT_EQ(b.hi_at(0), 500.f);
  EXPECT_EQ(b.lo_at(1), -7.f);
  EXPECT_EQ(b.hi_at(1), 500.f);
}

TEST(EarlyTermination, ErrorWithinThreshold) {
  const Scene scene = make_demo_scene();
  Camera cam;
  cam.width = cam.height = 64;
  cam.azimuth_deg = 20;
  RenderSettings rs;
  rs.ert_threshold = 1.0;
  Image full;
  auto full_stats = render(scene, cam, rs, full);
  ASSERT_TRUE(full_stats.ok());
  EXPECT_EQ(full_stats->rays_terminated_early, 0u);
  for (double t : {0.5, 0.9, 0.99}) {
    rs.ert_threshold = t;
    Image img;
    auto st = render(scene, cam, rs, img);
    ASSERT_TRUE(st.ok());
    EXPECT_GT(st->rays_terminated_early, 0u) << t;
    EXPECT_LT(st->samples, full_stats->samples) << t;
    double worst = 0.0;
    for (std::size_t i = 0; i < img.pixels.size(); ++i)
      for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(img.pixels[i][c] - full.pixels[i][c])));
    EXPECT_LE(worst, 1.0 - t + 1e-5) << t;
    EXPECT_GT(worst, 0.0) << t;
  }
}

}  // namespace
}  // namespace rvx

namespace rvx {
namespace {

TEST(EmptySpace, DistanceCountsBricksToTheNearestOccupiedOne) {
  Volume v;
  constexpr int B = kBrickCells;
  v.geometry.dims = {5 * B + 1, B + 1, B + 1};  // 5 x 1 x 1 bricks
  std::vector<std::uint8_t> voxels(v.geometry.voxel_count(), 0);
  voxels[v.geometry.linear_index(B - 1, B - 1, B - 1)] = 200;  // only brick 0 holds visible values
  v.voxels = voxels;
  TransferFunction tf;
  tf.points = {{100.0, {1.f, 1.f, 1.f, 0.f}}, {150.0, {1.f, 1.f, 1.f, 0.5f}}};
  const EmptySpaceMap m = classify_bricks(build_minmax_bricks(v, nullptr), ClassificationLut(tf, 1.0));
  EXPECT_EQ(m.distance, (std::vector<std::uint8_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(m.empty_bricks, 4u);
  tf.points[1].rgba.a = 0.f;  // nothing visible: no occupied brick, distance saturates
  const EmptySpaceMap none = classify_bricks(build_minmax_bricks(v, nullptr), ClassificationLut(tf, 1.0));
  EXPECT_EQ(none.distance, (std::vector<std::uint8_t>(5, 255)));
}

}  // namespace
}  // namespace rvx

namespace rvx {
namespace {

// The brick ranges against a plain fold over each brick's voxels (std::min / std::max, so a NaN
// voxel leaves a bound alone), for every voxel type, with extreme values and sizes that end in
// partial bricks and partial vector widths.
template <class T>
std::vector<T> random_voxels(std::size_t n, std::uint32_t seed) {
  test::XorShift32 next{seed};
  std::vector<T> v(n);
  for (auto& e : v) {
    const std::uint32_t r = next();
    if constexpr (std::is_same_v<T, float>) {
      e = (r % 97 == 0) ? std::numeric_limits<float>::quiet_NaN() : float(std::int32_t(r % 20001) - 10000) * 0.37f;
    } else {
      // A quarter at the type's extremes (the signed/unsigned orderings differ there).
      e = (r % 8 == 0) ? std::numeric_limits<T>::max() : (r % 8 == 1) ? std::numeric_limits<T>::lowest() : T(r >> 7);
    }
  }
  return v;
}

template <class T>
void expect_ranges_match_fold(const glm::ivec3& dims, std::uint32_t seed) {
  Volume v;
  v.geometry.dims = dims;
  const std::vector<T> voxels = random_voxels<T>(v.geometry.voxel_count(), seed);
  v.voxels = voxels;
  const MinMaxBricks b = build_minmax_bricks(v, nullptr);
  const glm::ivec3 count = b.count;
  ASSERT_EQ(b.brick_count(), std::size_t(count.x) * count.y * count.z);
  std::size_t checked = 0;
  for (int bz = 0; bz < count.z; ++bz)
    for (int by = 0; by < count.y; ++by)
      for (int bx = 0; bx < count.x; ++bx) {
        float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
        for (int k = bz * kBrickCells; k <= std::min(bz * kBrickCells + kBrickCells, dims.z - 1); ++k)
          for (int j = by * kBrickCells; j <= std::min(by * kBrickCells + kBrickCells, dims.y - 1); ++j)
            for (int i = bx * kBrickCells; i <= std::min(bx * kBrickCells + kBrickCells, dims.x - 1); ++i) {
              const float x = float(voxels[v.geometry.linear_index(i, j, k)]);
              lo = std::min(lo, x);
              hi = std::max(hi, x);
            }
        const std::size_t at = (std::size_t(bz) * count.y + std::size_t(by)) * count.x + std::size_t(bx);
        ASSERT_EQ(b.lo_at(at), lo) << bx << " " << by << " " << bz;
        ASSERT_EQ(b.hi_at(at), hi) << bx << " " << by << " " << bz;
        ++checked;
      }
  EXPECT_EQ(checked, b.brick_count());
}

// The one-pass bricks and map equal the two passes' (build_minmax_bricks, classify_bricks).
template <class T>
void expect_fused_equals_two_passes(const glm::ivec3& dims, std::uint32_t seed, const ClassificationLut& lut) {
  Volume v;
  v.geometry.dims = dims;
  v.voxels = random_voxels<T>(v.geometry.voxel_count(), seed);
  const MinMaxBricks b = build_minmax_bricks(v, nullptr);
  const EmptySpaceMap m = classify_bricks(b, lut);
  const auto [fb, fm] = build_bricks_and_classify(v, lut);
  ASSERT_EQ(fb.count, b.count);
  ASSERT_TRUE(std::get<std::vector<T>>(fb.lo) == std::get<std::vector<T>>(b.lo));
  ASSERT_TRUE(std::get<std::vector<T>>(fb.hi) == std::get<std::vector<T>>(b.hi));
  EXPECT_EQ(fm.count, m.count);
  EXPECT_EQ(fm.distance, m.distance);
  EXPECT_EQ(fm.empty_bricks, m.empty_bricks);
}

TEST(EmptySpace, OnePassBricksAndMapEqualTheTwoPasses) {
  TransferFunction tf;
  tf.points = {{0.0, {1.f, 1.f, 1.f, 0.f}}, {200.0, {1.f, 1.f, 1.f, 0.f}}, {201.0, {1.f, 1.f, 1.f, 0.4f}},
               {203.0, {1.f, 1.f, 1.f, 0.f}}, {3000.0, {1.f, 1.f, 1.f, 0.f}}};
  const ClassificationLut lut(tf, 0.5);
  for (const glm::ivec3 dims : {glm::ivec3(1, 1, 1), glm::ivec3(17, 33, 13), glm::ivec3(70, 21, 5), glm::ivec3(261, 9, 6)}) {
    SCOPED_TRACE(std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z));
    expect_fused_equals_two_passes<std::uint8_t>(dims, 5, lut);
    expect_fused_equals_two_passes<std::int16_t>(dims, 6, lut);
    expect_fused_equals_two_passes<std::uint16_t>(dims, 7, lut);
    expect_fused_equals_two_passes<float>(dims, 8, lut);
  }
}

TEST(EmptySpace, BrickRangesEqualAPlainFoldForEveryVoxelType) {
  for (const glm::ivec3 dims : {glm::ivec3(1, 1, 1), glm::ivec3(2, 1, 3), glm::ivec3(5, 9, 2), glm::ivec3(17, 33, 13),
                                glm::ivec3(41, 6, 9), glm::ivec3(70, 21, 5)}) {
    SCOPED_TRACE(std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z));
    expect_ranges_match_fold<std::uint8_t>(dims, 1);
    expect_ranges_match_fold<std::int16_t>(dims, 2);
    expect_ranges_match_fold<std::uint16_t>(dims, 3);
    expect_ranges_match_fold<float>(dims, 4);
  }
}

// Bricks built while a reader fills the voxels (VolumeBricksBuilder, fed in uneven pieces) are
// bitwise the renderer's (build_minmax_bricks), for every voxel type and odd sizes; the cache
// takes them instead of building its own and makes the same map; a copy of the voxels (another
// buffer) or edited voxels (another fingerprint) are not taken for them.
template <class T>
void expect_reader_bricks_equal_renderers(const glm::ivec3& dims, std::uint32_t seed, const ClassificationLut& lut) {
  Volume v;
  v.geometry.dims = dims;
  std::vector<T> voxels = random_voxels<T>(v.geometry.voxel_count(), seed);
  std::vector<T> filled;
  filled.reserve(voxels.size());
  VolumeBricksBuilder<T> builder(dims);
  test::XorShift32 rng{seed + 100};
  while (filled.size() < voxels.size()) {
    const std::size_t n = std::min<std::size_t>(voxels.size() - filled.size(), 1 + rng() % 700);
    filled.insert(filled.end(), voxels.begin() + std::ptrdiff_t(filled.size()), voxels.begin() + std::ptrdiff_t(filled.size() + n));
    builder.read_up_to(filled.data(), filled.size());
  }
  auto bricks = std::make_shared<const VolumeBricks>(builder.finish(filled));
  v.voxels = std::move(filled);
  v.bricks = bricks;
  ASSERT_TRUE(bricks->describe(v));
  const MinMaxBricks b = build_minmax_bricks(v, nullptr);
  ASSERT_EQ(bricks->count, b.count);
  ASSERT_TRUE(std::get<std::vector<T>>(bricks->lo) == std::get<std::vector<T>>(b.lo));
  ASSERT_TRUE(std::get<std::vector<T>>(bricks->hi) == std::get<std::vector<T>>(b.hi));
  // Bit for bit (operator== on float would let -0 pass for +0).
  ASSERT_EQ(std::memcmp(std::get<std::vector<T>>(bricks->lo).data(), std::get<std::vector<T>>(b.lo).data(), b.brick_count() * sizeof(T)), 0);
  ASSERT_EQ(std::memcmp(std::get<std::vector<T>>(bricks->hi).data(), std::get<std::vector<T>>(b.hi).data(), b.brick_count() * sizeof(T)), 0);
  // The whole-volume builder too.
  const VolumeBricks whole = build_volume_bricks(v);
  ASSERT_TRUE(std::get<std::vector<T>>(whole.lo) == std::get<std::vector<T>>(b.lo));
  EXPECT_TRUE(whole.describe(v));

  EmptySpaceCache with, without;
  const EmptySpaceMap m = with.get(v, nullptr, lut, nullptr);
  EXPECT_EQ(with.brick_builds, 0);  // the volume's bricks taken
  EXPECT_EQ(with.map_builds, 1);
  Volume plain = v;  // copies the voxels: another buffer, so the bricks do not describe it
  EXPECT_FALSE(bricks->describe(plain));
  const EmptySpaceMap ref = without.get(plain, nullptr, lut, nullptr);
  EXPECT_EQ(without.brick_builds, 1);
  EXPECT_EQ(m.count, ref.count);
  EXPECT_EQ(m.distance, ref.distance);
  EXPECT_EQ(m.empty_bricks, ref.empty_bricks);
  with.get(v, nullptr, lut, nullptr);
  EXPECT_EQ(with.map_builds, 1);  // kept
  // Edited in place (every voxel, so the fingerprint sees it): the cache builds its own.
  if (v.geometry.voxel_count() > 1) {
    for (auto& x : std::get<std::vector<T>>(v.voxels)) x = T(x / 2);
    EXPECT_FALSE(bricks->describe(v));
    with.get(v, nullptr, lut, nullptr);
    EXPECT_EQ(with.brick_builds, 1);
  }
}

TEST(EmptySpace, ReaderBricksAreTheRenderersBitForBit) {
  TransferFunction tf;
  tf.points = {{0.0, {1.f, 1.f, 1.f, 0.f}}, {200.0, {1.f, 1.f, 1.f, 0.f}}, {201.0, {1.f, 1.f, 1.f, 0.4f}},
               {203.0, {1.f, 1.f, 1.f, 0.f}}, {3000.0, {1.f, 1.f, 1.f, 0.f}}};
  const ClassificationLut lut(tf, 0.5);
  for (const glm::ivec3 dims : {glm::ivec3(1, 1, 1), glm::ivec3(2, 1, 3), glm::ivec3(17, 33, 13), glm::ivec3(70, 21, 5),
                                glm::ivec3(261, 9, 6)}) {
    SCOPED_TRACE(std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z));
    expect_reader_bricks_equal_renderers<std::uint8_t>(dims, 21, lut);
    expect_reader_bricks_equal_renderers<std::int16_t>(dims, 22, lut);
    expect_reader_bricks_equal_renderers<std::uint16_t>(dims, 23, lut);
    expect_reader_bricks_equal_renderers<float>(dims, 24, lut);
  }
}

// The distances against the definition: the chessboard distance to the nearest occupied brick,
// capped at 255, on random occupancies (rows wider than 64 bricks included) and on a long row
// whose far end saturates.
TEST(EmptySpace, DistanceEqualsTheChessboardDistanceToTheNearestOccupiedBrick) {
  TransferFunction tf;
  tf.points = {{0.0, {1.f, 1.f, 1.f, 0.f}}, {0.4, {1.f, 1.f, 1.f, 0.f}}, {0.6, {1.f, 1.f, 1.f, 0.5f}}, {1.0, {1.f, 1.f, 1.f, 0.5f}}};
  const ClassificationLut lut(tf, 1.0);
  struct Case {
    glm::ivec3 count;
    int one_in;  // occupied bricks: about one in this many
  };
  test::XorShift32 next{12345};
  for (const Case c : {Case{{70, 9, 13}, 150}, Case{{5, 5, 5}, 40}, Case{{130, 3, 4}, 400}, Case{{300, 1, 1}, 0},
                       Case{{64, 64, 1}, 900}}) {
    MinMaxBricks b;
    b.count = c.count;
    const std::size_t n = std::size_t(c.count.x) * c.count.y * c.count.z;
    std::vector<float> range(n, 0.f);
    std::vector<glm::ivec3> occupied;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t x = next();
      const bool on = c.one_in == 0 ? i == 0 : x % std::uint32_t(c.one_in) == 0;
      if (!on) continue;
      range[i] = 1.f;
      occupied.push_back({int(i % std::size_t(c.count.x)), int(i / std::size_t(c.count.x) % std::size_t(c.count.y)),
                          int(i / (std::size_t(c.count.x) * c.count.y))});
    }
    b.lo = range;
    b.hi = range;
    const EmptySpaceMap m = classify_bricks(b, lut);
    ASSERT_EQ(m.distance.size(), n);
    EXPECT_EQ(m.empty_bricks, n - occupied.size());
    for (std::size_t i = 0; i < n; ++i) {
      const glm::ivec3 p(int(i % std::size_t(c.count.x)), int(i / std::size_t(c.count.x) % std::size_t(c.count.y)),
                         int(i / (std::size_t(c.count.x) * c.count.y)));
      int best = 255;
      for (const glm::ivec3& o : occupied) {
        const glm::ivec3 d = glm::abs(o - p);
        best = std::min(best, std::max({d.x, d.y, d.z}));
      }
      ASSERT_EQ(int(m.distance[i]), best) << p.x << " " << p.y << " " << p.z;
    }
  }
}

}  // namespace
}  // namespace rvx

namespace rvx {
namespace {

// The occupancy (four bricks at a time, from the bounds in the voxel type) against
// ClassificationLut::transparent brick by brick, for every voxel type: random ranges over the
// type's values and a table with narrow opaque bands; for float also NaN, infinite and inverted
// ranges.
template <class T>
void expect_occupancy_matches_transparent(const ClassificationLut& lut, std::uint32_t seed) {
  test::XorShift32 next{seed};
  constexpr std::size_t n = 1003;  // not a multiple of 4: the scalar tail too
  std::vector<T> lo(n), hi(n);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (std::is_same_v<T, float>) {
      const float special[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                               -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::max(),
                               -std::numeric_limits<float>::max(), 0.f, -0.f};
      auto value = [&] {
        const std::uint32_t r = next();
        return r % 11 == 0 ? special[r / 11 % 7] : float(std::int32_t(r % 4001) - 1500) * 0.83f;
      };
      lo[i] = value();
      hi[i] = next() % 13 == 0 ? value() : lo[i] + float(next() % 300);  // sometimes inverted
    } else {
      const T a = T(next() >> 8), b = T(next() >> 8);
      lo[i] = std::min(a, b);
      hi[i] = next() % 3 == 0 ? lo[i] : std::max(a, b);
    }
  }
  MinMaxBricks b;
  b.count = {int(n), 1, 1};
  b.lo = lo;
  b.hi = hi;
  const EmptySpaceMap m = classify_bricks(b, lut);
  std::size_t visible = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool expect = !lut.transparent(float(lo[i]), float(hi[i]));
    ASSERT_EQ(m.distance[i] == 0, expect) << i << ": " << float(lo[i]) << " " << float(hi[i]);
    visible += expect;
  }
  EXPECT_GT(visible, 0u);
  EXPECT_LT(visible, n);
}

TEST(EmptySpace, OccupancyEqualsTheTablesTransparencyForEveryVoxelType) {
  TransferFunction tf;
  tf.points = {{-1000.0, {1.f, 1.f, 1.f, 0.f}}, {100.0, {1.f, 1.f, 1.f, 0.f}}, {101.0, {1.f, 1.f, 1.f, 0.3f}},
               {102.0, {1.f, 1.f, 1.f, 0.f}},   {220.0, {1.f, 1.f, 1.f, 0.f}}, {240.0, {1.f, 1.f, 1.f, 0.6f}},
               {3000.0, {1.f, 1.f, 1.f, 0.f}}};
  const ClassificationLut lut(tf, 0.5);
  expect_occupancy_matches_transparent<std::uint8_t>(lut, 11);
  expect_occupancy_matches_transparent<std::int16_t>(lut, 12);
  expect_occupancy_matches_transparent<std::uint16_t>(lut, 13);
  expect_occupancy_matches_transparent<float>(lut, 14);
}

// The octant distances against their definition: for octant o (bit a: up axis a), the
// chessboard distance to the nearest occupied brick b' with (b' - b) sign >= 0 on every axis,
// capped at 255; on random occupancies (rows wider than 16 and 64 bricks, odd sizes) and on a
// long row whose far end saturates one way and not the other.
TEST(EmptySpace, OctantDistanceEqualsTheChessboardDistanceToTheNearestOccupiedBrickAhead) {
  TransferFunction tf;
  tf.points = {{0.0, {1.f, 1.f, 1.f, 0.f}}, {0.4, {1.f, 1.f, 1.f, 0.f}}, {0.6, {1.f, 1.f, 1.f, 0.5f}}, {1.0, {1.f, 1.f, 1.f, 0.5f}}};
  const ClassificationLut lut(tf, 1.0);
  struct Case {
    glm::ivec3 count;
    int one_in;  // occupied bricks: about one in this many (0: only brick 0)
  };
  test::XorShift32 next{777};
  int checked = 0;
  for (const Case c : {Case{{70, 9, 13}, 150}, Case{{5, 5, 5}, 40}, Case{{33, 17, 6}, 60}, Case{{300, 1, 1}, 0},
                       Case{{1, 40, 30}, 200}, Case{{20, 20, 20}, 0}, Case{{8, 8, 8}, 1000000}}) {
    MinMaxBricks b;
    b.count = c.count;
    const std::size_t n = std::size_t(c.count.x) * c.count.y * c.count.z;
    std::vector<float> range(n, 0.f);
    std::vector<glm::ivec3> occupied;
    auto at = [&](std::size_t i) {
      return glm::ivec3(int(i % std::size_t(c.count.x)), int(i / std::size_t(c.count.x) % std::size_t(c.count.y)),
                        int(i / (std::size_t(c.count.x) * c.count.y)));
    };
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t x = next();
      const bool on = c.one_in == 0 ? i == 0 : x % std::uint32_t(c.one_in) == 0;
      if (!on) continue;
      range[i] = 1.f;
      occupied.push_back(at(i));
    }
    b.lo = range;
    b.hi = range;
    const EmptySpaceMap m = classify_bricks(b, lut);
    for (int o = 0; o < 8; ++o) {
      SCOPED_TRACE("octant " + std::to_string(o) + ", " + std::to_string(c.count.x) + "x" + std::to_string(c.count.y) +
                   "x" + std::to_string(c.count.z));
      const glm::ivec3 sign(o & 1 ? 1 : -1, o & 2 ? 1 : -1, o & 4 ? 1 : -1);
      const std::vector<std::uint8_t> d = octant_distances(m, o);
      ASSERT_EQ(d.size(), n);
      for (std::size_t i = 0; i < n; ++i) {
        const glm::ivec3 p = at(i);
        int best = 255;
        for (const glm::ivec3& q : occupied) {
          const glm::ivec3 ahead = (q - p) * sign;
          if (ahead.x < 0 || ahead.y < 0 || ahead.z < 0) continue;
          best = std::min(best, std::max({ahead.x, ahead.y, ahead.z}));
        }
        ASSERT_EQ(int(d[i]), best) << p.x << " " << p.y << " " << p.z;
        ASSERT_GE(d[i], m.distance[i]);  // the box ahead holds the cube's part ahead
      }
      ++checked;
    }
    // Built with the map (beside its cube distances): the same distances, for any set of octants.
    for (const unsigned mask : {0x01u, 0x82u, 0xffu}) {
      const EmptySpaceMap with = classify_bricks(b, lut, mask);
      EXPECT_EQ(with.distance, m.distance);
      EXPECT_EQ(with.empty_bricks, m.empty_bricks);
      for (int o = 0; o < 8; ++o) {
        if (mask >> o & 1u) EXPECT_EQ(with.octant[o], octant_distances(m, o)) << "octant " << o << " mask " << mask;
        else EXPECT_TRUE(with.octant[o].empty()) << "octant " << o << " mask " << mask;
      }
    }
  }
  EXPECT_EQ(checked, 56);
}

// A 61 x 70 x 38 grid of anisotropic voxels: `bone` where shell(x, y, z, r) holds (mm from the
// grid's centre voxel (28, 36, 18), r the distance), `soft` inside radius_mm, `air` outside; the
// table shows bone only, so the soft interior and the air are both empty space.
template <class T, class Shell>
Scene shells_scene(T bone, T soft, T air, double radius_mm, Shell shell) {
  Scene scene;
  Volume v;
  v.geometry.dims = {61, 70, 38};
  v.geometry.spacing_mm = {0.5, 0.45, 0.8};
  std::vector<T> voxels(v.geometry.voxel_count());
  for (int k = 0; k < v.geometry.dims.z; ++k)
    for (int j = 0; j < v.geometry.dims.y; ++j)
      for (int i = 0; i < v.geometry.dims.x; ++i) {
        const double x = (i - 28) * 0.5, y = (j - 36) * 0.45, z = (k - 18) * 0.8;
        const double r = std::sqrt(x * x + y * y + z * z);
        voxels[v.geometry.linear_index(i, j, k)] = shell(x, y, z, r) ? bone : r < radius_mm ? soft : air;
      }
  v.voxels = voxels;
  scene.volume = v;
  scene.transfer_function.points = {{double(soft) + 0.25 * (double(bone) - double(soft)), {1.f, 1.f, 1.f, 0.f}},
                                    {double(bone), {1.f, 0.9f, 0.8f, 0.3f}}};
  return scene;
}

// f(camera, settings) for the shell scenes' views: parallel and perspective, each azimuth, elevations
// 0, 10 (at a step of 0.31 mm, off the voxel grid) and -63, flat and shaded. Returns how many.
template <class F>
int for_each_shell_view(std::initializer_list<double> azimuths, F f) {
  int n = 0;
  for (auto proj : {Projection::parallel, Projection::perspective})
    for (double az : azimuths)
      for (double el : {0.0, 10.0, -63.0})
        for (bool shading : {false, true}) {
          const Camera cam = square_view(proj, az, el, 40);
          RenderSettings rs;
          rs.step_mm = el == 10.0 ? 0.31 : 0.0;
          rs.shading = shading;
          SCOPED_TRACE("proj " + std::to_string(int(proj)) + " az " + std::to_string(az) + " el " + std::to_string(el));
          f(cam, rs);
          ++n;
        }
  return n;
}

// Views whose rays lie in one octant or straddle several (perspective), with direction
// components exactly 0 (axis-aligned parallel views), through shells in air and in a
// transparent interior, for every voxel type: skips by the octant distances pass over
// opacity-0 samples only (bitwise the image without skipping, and the same sample counts).
template <class T>
void expect_octant_skips_exact(T bone, T soft, T air) {
  const Scene scene = shells_scene(bone, soft, air, 12.0, [](double x, double, double, double r) {
    return std::abs(r - 12.0) < 0.7 || std::abs(r - 5.0) < 0.5 || (std::abs(x - 3.0) < 0.6 && r < 12.0);
  });
  const int checked = for_each_shell_view({0.0, 30.0, 90.0, 200.0}, [&](const Camera& cam, const RenderSettings& rs) {
    const Pair p = render_both(scene, cam, rs);
    EXPECT_TRUE(bitwise_equal(p.on, p.off));
    EXPECT_EQ(p.on_stats.samples + p.on_stats.samples_skipped, p.off_stats.samples);
    EXPECT_GT(p.on_stats.samples_skipped, 0u);
  });
  EXPECT_EQ(checked, 48);
}

TEST(EmptySpace, OctantSkipsBitwiseIdenticalForEveryVoxelType) {
  expect_octant_skips_exact<std::uint8_t>(220, 60, 5);
  expect_octant_skips_exact<std::int16_t>(1500, 40, -1000);
  expect_octant_skips_exact<std::uint16_t>(3000, 1100, 10);
  expect_octant_skips_exact<float>(1500.f, 40.f, -1000.f);
}

// The occupied super-bricks on the shell: a 3x3x3 block of occupied super-bricks inside a 5x5x5
// grid has 26 on its shell (its centre's six neighbours are occupied); filled, the grid's 98 on
// its faces; one occupied brick makes its super-brick the shell; none, no shell.
TEST(EmptySpace, ShellHoldsTheOccupiedSuperBricksWithAnEmptyOrOutsideNeighbour) {
  constexpr int side = 1 << kSuperBrickShift;
  auto map_of = [](const glm::ivec3& count, auto occupied) {
    EmptySpaceMap m;
    m.count = count;
    m.distance.assign(std::size_t(count.x) * count.y * count.z, 7);
    for (int z = 0; z < count.z; ++z)
      for (int y = 0; y < count.y; ++y)
        for (int x = 0; x < count.x; ++x)
          if (occupied(glm::ivec3(x, y, z)))
            m.distance[(std::size_t(z) * count.y + std::size_t(y)) * count.x + std::size_t(x)] = 0;
    return m;
  };
  const glm::ivec3 count(5 * side, 5 * side - 1, 5 * side - 2);  // the last super-bricks partial
  auto block = [&](const glm::ivec3& b) {
    const glm::ivec3 s = b / side;
    return s.x >= 1 && s.x <= 3 && s.y >= 1 && s.y <= 3 && s.z >= 1 && s.z <= 3 && (b.x + b.y + b.z) % 5 == 0;
  };
  const std::vector<std::uint32_t> shell = occupied_shell(map_of(count, block));
  EXPECT_EQ(shell.size(), 26u);
  const std::uint32_t centre = (2u * 5u + 2u) * 5u + 2u;
  EXPECT_EQ(std::count(shell.begin(), shell.end(), centre), 0);
  EXPECT_EQ(occupied_shell(map_of(count, [](const glm::ivec3&) { return true; })).size(), 5u * 5u * 5u - 27u);
  const std::vector<std::uint32_t> one = occupied_shell(map_of(count, [](const glm::ivec3& b) { return b == glm::ivec3(9, 0, 13); }));
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], std::uint32_t((3 * 5 + 0) * 5 + 9 / side));
  EXPECT_TRUE(occupied_shell(map_of(count, [](const glm::ivec3&) { return false; })).empty());
}

// Every point of every pixel's ray whose cell lies in an occupied brick lies at or after the
// pixel's front (rays marched densely in double; parallel and perspective views, the volume's
// index space rotated and anisotropic), and most rays, meeting no occupied brick's super-brick
// box, have front +inf.
TEST(EmptySpace, OccupiedDepthBoundsEveryOccupiedPointOfEveryRay) {
  const glm::ivec3 dims(45, 38, 29);
  VolumeGeometry g;
  g.dims = dims;
  g.spacing_mm = {0.9, 1.1, 1.6};
  g.origin_mm = {-20.0, -15.0, -25.0};
  const double c = std::cos(0.4), s = std::sin(0.4);
  g.direction = glm::dmat3(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);
  const glm::ivec3 count((dims - 1 + kBrickCells - 1) / kBrickCells);
  EmptySpaceMap m;
  m.count = count;
  m.distance.assign(std::size_t(count.x) * count.y * count.z, 3);
  auto occupied = [&](const glm::ivec3& b) {
    return (b.x == 2 && b.y == 3 && b.z == 1) || (b.x == 9 && b.y == 1 && b.z == 5) || (b.x == 0 && b.y == 9 && b.z == 6);
  };
  for (int z = 0; z < count.z; ++z)
    for (int y = 0; y < count.y; ++y)
      for (int x = 0; x < count.x; ++x)
        if (occupied({x, y, z})) m.distance[(std::size_t(z) * count.y + std::size_t(y)) * count.x + std::size_t(x)] = 0;
  m.shell = occupied_shell(m);
  m.has_shell = true;
  const glm::dmat4 to_world = g.index_to_world_matrix(), to_index = g.world_to_index_matrix();
  const glm::dvec3 centre = glm::dvec3(to_world * glm::dvec4(glm::dvec3(dims - 1) * 0.5, 1.0));
  int checked = 0, met = 0, missed = 0;
  for (auto proj : {Projection::parallel, Projection::perspective})
    for (double az : {0.0, 33.0, 141.0, 270.0})
      for (double el : {0.0, 27.0, -80.0}) {
        Camera cam;
        cam.width = cam.height = 23;
        cam.projection = proj;
        cam.azimuth_deg = az;
        cam.elevation_deg = el;
        const View view = make_view(cam, centre, 45.0);
        OccupiedDepth depth;
        build_occupied_depth(m, view, to_world, 0, 0, cam.width - 1, cam.height - 1, depth);
        for (int y = 0; y < cam.height; ++y)
          for (int x = 0; x < cam.width; ++x) {
            const Ray r = view.pixel_ray(x, y);
            const float front = depth.front[depth.at(x, y)];
            bool any = false;
            // The ray's stretch inside the volume's box (slabs in index space).
            const glm::dvec3 o = glm::dvec3(to_index * glm::dvec4(r.origin, 1.0));
            const glm::dvec3 d = glm::dvec3(to_index * glm::dvec4(r.dir, 0.0));
            double t0 = r.t_min, t1 = 1e9;
            for (int a = 0; a < 3; ++a) {
              double ta = (-0.5 - o[a]) / d[a], tb = (dims[a] - 0.5 - o[a]) / d[a];
              if (ta > tb) std::swap(ta, tb);
              t0 = std::max(t0, ta);
              t1 = std::min(t1, tb);
            }
            for (double t = t0; t < t1; t += 0.02) {
              const glm::dvec3 p = o + t * d;
              const glm::ivec3 cell = glm::clamp(glm::ivec3(glm::floor(p)), glm::ivec3(0), dims - 2);
              if (!occupied(cell / kBrickCells)) continue;
              any = true;
              ASSERT_GE(t, double(front)) << x << " " << y;
            }
            met += any ? 1 : 0;
            missed += std::isinf(front) ? 1 : 0;
          }
        ++checked;
      }
  EXPECT_EQ(checked, 24);
  EXPECT_GT(met, 0);
  EXPECT_GT(missed, 24 * 23 * 23 / 4);  // three small boxes: most rays meet none
}

// The march from the pixels' occupied-brick depth bounds: bitwise the image of the brick skips
// alone, with the same counts of samples classified and passed over, for every voxel type,
// parallel and perspective views, shaded, jittered or not, and with a mesh (the demo's
// instrument: a jump stops before a surface hit's segment).
template <class T>
void expect_depth_bounds_exact(T bone, T soft, T air) {
  const Scene scene = shells_scene(bone, soft, air, 9.0, [](double x, double y, double z, double r) {
    const double r2 = std::sqrt((x - 9) * (x - 9) + y * y + (z + 8) * (z + 8));
    return std::abs(r - 9.0) < 0.7 || r2 < 2.5 || (std::abs(x - 3.0) < 0.6 && r < 9.0);
  });
  const int checked = for_each_shell_view({0.0, 30.0, 200.0}, [&](const Camera& cam, RenderSettings rs) {
    rs.jitter = cam.azimuth_deg != 30.0;
    Image with, without;
    rs.empty_space_depth = true;
    const auto a = render(scene, cam, rs, with);
    rs.empty_space_depth = false;
    const auto b = render(scene, cam, rs, without);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(bitwise_equal(with, without));
    EXPECT_EQ(a->samples, b->samples);
    EXPECT_EQ(a->samples_skipped, b->samples_skipped);
    EXPECT_EQ(a->rays_terminated_early, b->rays_terminated_early);
    EXPECT_GT(a->samples_skipped, a->samples);
  });
  EXPECT_EQ(checked, 36);
}

TEST(EmptySpace, DepthBoundsBitwiseTheBrickSkipsForEveryVoxelType) {
  expect_depth_bounds_exact<std::uint8_t>(220, 60, 5);
  expect_depth_bounds_exact<std::int16_t>(1500, 40, -1000);
  expect_depth_bounds_exact<std::uint16_t>(3000, 1100, 10);
  expect_depth_bounds_exact<float>(1500.f, 40.f, -1000.f);
}

TEST(EmptySpace, DepthBoundsBitwiseTheBrickSkipsWithAMesh) {
  const Scene scene = make_demo_scene();
  ASSERT_FALSE(scene.meshes.empty());
  int checked = 0;
  for (auto proj : {Projection::parallel, Projection::perspective})
    for (double az : {0.0, 37.0, 200.0})
      for (double el : {0.0, -60.0}) {
        const Camera cam = square_view(proj, az, el, 48);
        RenderSettings rs;
        rs.step_mm = az == 37.0 ? 0.37 : 0.0;
        rs.shading = el != 0.0;
        Image with, without;
        const auto a = render(scene, cam, rs, with);
        rs.empty_space_depth = false;
        const auto b = render(scene, cam, rs, without);
        ASSERT_TRUE(a.ok() && b.ok());
        SCOPED_TRACE("az " + std::to_string(az) + " el " + std::to_string(el));
        EXPECT_TRUE(bitwise_equal(with, without));
        EXPECT_EQ(a->samples, b->samples);
        EXPECT_EQ(a->samples_skipped, b->samples_skipped);
        EXPECT_EQ(a->rays_terminated_early, b->rays_terminated_early);
        ++checked;
      }
  EXPECT_EQ(checked, 12);
}

// A view builds the octant distances its rays need, once; a turn into another octant builds
// that one, and the map's rebuild drops them.
TEST(EmptySpace, CacheBuildsTheOctantsAViewNeedsOnce) {
  const Scene scene = make_demo_scene();
  CachedView view(24);
  const FrameCache& cache = view.frame_cache;
  Camera cam = view.cam;
  cam.projection = Projection::parallel;
  cam.azimuth_deg = 30.0;
  cam.elevation_deg = 10.0;
  Image img;
  ASSERT_TRUE(render(scene, cam, view.rs, img).ok());
  EXPECT_EQ(cache.octant_builds(), 1);
  ASSERT_TRUE(render(scene, cam, view.rs, img).ok());
  EXPECT_EQ(cache.octant_builds(), 1);
  cam.azimuth_deg = 210.0;  // the other way along two axes
  ASSERT_TRUE(render(scene, cam, view.rs, img).ok());
  EXPECT_EQ(cache.octant_builds(), 2);
  cam.azimuth_deg = 30.0;
  ASSERT_TRUE(render(scene, cam, view.rs, img).ok());
  EXPECT_EQ(cache.octant_builds(), 2);
  RenderSettings no = view.rs;
  no.empty_space_skipping = false;
  ASSERT_TRUE(render(scene, cam, no, img).ok());
  EXPECT_EQ(cache.octant_builds(), 2);  // no skipping: none needed
}

}  // namespace
}  // namespace rvx
