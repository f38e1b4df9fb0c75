// Compositing of a translucent triangle with a homogeneous slab, against values worked out by
// hand from the front-to-back rule C += (1 - A) a c, A += (1 - A) a and the volume's opacity over
// a length l, 1 - (1 - a)^(l / unit).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/caster.h"
#include "render/volume/compositor.h"
#include "render/volume/dispatch.h"
#include "render/volume/empty_space.h"
#include "scene/demo_scene.h"

namespace rvx {
namespace {

constexpr double kSlabOpacityPerMm = 0.1;
const glm::vec3 kSlabColor(1.f, 0.5f, 0.25f);
constexpr double kMeshOpacity = 0.4;
const glm::vec3 kMeshColor(0.2f, 0.6f, 1.f);

// 8 x 20 x 8 voxels of 1 mm, value 100: along +y (the anterior view's rays) the slab spans
// y in [-0.5, 19.5], 20 mm.
Scene slab_scene(double triangle_y_mm) {
  Scene scene;
  Volume v;
  v.geometry.dims = {8, 20, 8};
  v.voxels = std::vector<float>(v.geometry.voxel_count(), 100.f);
  scene.volume = std::move(v);
  scene.transfer_function.opacity_unit_distance_mm = 1.0;
  scene.transfer_function.points = {{0.0, {0.f, 0.f, 0.f, 0.f}},
                                    {100.0, {kSlabColor.r, kSlabColor.g, kSlabColor.b, float(kSlabOpacityPerMm)}}};
  TriangleMesh tri;
  tri.name = "triangle";
  tri.vertices = {{-20.f, float(triangle_y_mm), -20.f}, {30.f, float(triangle_y_mm), -20.f},
                  {3.5f, float(triangle_y_mm), 30.f}};
  tri.triangles = {{0, 1, 2}};
  tri.rgba = glm::vec4(kMeshColor, float(kMeshOpacity));
  scene.meshes.push_back(tri);
  return scene;
}

glm::vec4 centre_pixel(const Scene& scene, RenderSettings settings) {
  Camera cam;
  cam.width = cam.height = 33;
  Image image;
  settings.ert_threshold = 1.0;
  auto stats = render(scene, cam, settings, image);
  EXPECT_TRUE(stats.ok()) << (stats.ok() ? "" : stats.error());
  return image.at(16, 16);
}

double volume_alpha(double length_mm) { return 1.0 - std::pow(1.0 - kSlabOpacityPerMm, length_mm); }

// Expected pixel for the slab with the triangle `depth_mm` behind the slab's front face
// (negative: in front of the slab; beyond 20: behind it).
glm::dvec4 expected(double depth_mm) {
  const double L = 20.0;
  const double before = std::clamp(depth_mm, 0.0, L), after = L - before;
  glm::dvec3 c(0.0);
  double a = 0.0;
  auto add = [&](const glm::vec3& rgb, double alpha) {
    c += (1.0 - a) * alpha * glm::dvec3(rgb);
    a += (1.0 - a) * alpha;
  };
  add(kSlabColor, volume_alpha(before));
  add(kMeshColor, kMeshOpacity);
  add(kSlabColor, volume_alpha(after));
  return glm::dvec4(c, a);  // black background
}

void expect_pixel(const glm::vec4& got, const glm::dvec4& want) {
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], want[i], 2e-5) << "channel " << i;
}

TEST(Compositing, TriangleInFrontOfSlab) {
  expect_pixel(centre_pixel(slab_scene(-5.0), {}), expected(-5.5));
}

TEST(Compositing, TriangleInsideSlab) {
  // y = 7.3 mm is 7.8 mm behind the slab's front face at y = -0.5.
  expect_pixel(centre_pixel(slab_scene(7.3), {}), expected(7.8));
}

TEST(Compositing, TriangleBehindSlab) {
  expect_pixel(centre_pixel(slab_scene(25.0), {}), expected(25.5));
}

TEST(Compositing, CorrectedResultDoesNotDependOnStep) {
  for (double step : {0.5, 0.7, 1.3, 3.0}) {
    RenderSettings s;
    s.step_mm = step;
    expect_pixel(centre_pixel(slab_scene(7.3), s), expected(7.8));
  }
}

TEST(Compositing, WithoutCorrectionTheSplitSampleIsCompositedWhole) {
  // Step 0.5: the hit at 7.8 mm lies in the segment [7.5, 8.0) whose midpoint 7.75 is in front of
  // it, so the naive merge composites 8.0 mm of slab before the triangle and 12 mm after.
  RenderSettings s;
  s.step_mm = 0.5;
  s.opacity_correction = false;
  s.jitter = false;  // the segment grid starts at the slab's face
  expect_pixel(centre_pixel(slab_scene(7.3), s), expected(8.0));
}

// Pre-integrated classification of the homogeneous slab is the analytic pixel: the segment
// split by the triangle keeps exactly its corrected opacity in its two parts, whatever the step
// and the per-pixel phase (a homogeneous slab does not depend on where the samples fall).
TEST(Compositing, PreintegratedSlabIsTheAnalyticPixelAtAnyStepAndPhase) {
  for (const bool jitter : {false, true})
    for (double step : {0.5, 0.7, 1.3, 3.0}) {
      RenderSettings s;
      s.classify = SegmentClassification::preintegrated;
      s.jitter = jitter;
      s.step_mm = step;
      SCOPED_TRACE("step " + std::to_string(step) + (jitter ? " jitter" : ""));
      expect_pixel(centre_pixel(slab_scene(7.3), s), expected(7.8));
      expect_pixel(centre_pixel(slab_scene(-5.0), s), expected(-5.5));
      expect_pixel(centre_pixel(slab_scene(25.0), s), expected(25.5));
    }
}

// Jitter moves the samples, not the physics: point-sampled, the corrected slab pixel is the
// analytic one for every phase too.
TEST(Compositing, JitteredPointSamplingOfTheSlabIsTheAnalyticPixel) {
  for (double step : {0.5, 1.3}) {
    RenderSettings s;
    s.jitter = true;
    s.step_mm = step;
    expect_pixel(centre_pixel(slab_scene(7.3), s), expected(7.8));
  }
}

TEST(Compositing, OpacityCorrectionFormula) {
  // O' = 1 - (1 - O)^(t / |s|)
  EXPECT_FLOAT_EQ(corrected_opacity(0.5f, 1.f), 0.5f);
  EXPECT_FLOAT_EQ(corrected_opacity(0.5f, 0.5f), float(1.0 - std::sqrt(0.5)));
  EXPECT_FLOAT_EQ(corrected_opacity(0.3f, 0.f), 0.f);
  // Two parts of a split sample transmit what the whole sample does.
  const float o = 0.37f, f = 0.28f;
  EXPECT_NEAR((1.f - corrected_opacity(o, f)) * (1.f - corrected_opacity(o, 1.f - f)), 1.f - o, 1e-6f);
}

TEST(Compositing, EarlyTerminationStopsAtThreshold) {
  // An opaque-ish slab: 20 mm at 0.5/mm reaches 0.99 well inside; ERT must stop there and the
  // opacity error stays below 1 - threshold.
  Scene scene = slab_scene(-5.0);
  scene.meshes.clear();
  scene.transfer_function.points.back().rgba.a = 0.5f;
  Camera cam;
  cam.width = cam.height = 9;
  Image with, without;
  RenderSettings s;
  s.ert_threshold = 0.99;
  auto st = render(scene, cam, s, with);
  ASSERT_TRUE(st.ok());
  EXPECT_GT(st->rays_terminated_early, 0u);
  s.ert_threshold = 1.0;
  auto full = render(scene, cam, s, without);
  ASSERT_TRUE(full.ok());
  EXPECT_EQ(full->rays_terminated_early, 0u);
  EXPECT_LT(st->samples, full->samples);
  const float exact = float(1.0 - std::pow(0.5, 20.0));
  EXPECT_NEAR(without.at(4, 4).a, exact, 1e-5f);
  EXPECT_GE(with.at(4, 4).a, 0.99f);
  EXPECT_LE(exact - with.at(4, 4).a, 0.01f);
}

TEST(HitList, KeepsNearestSortedAndCountsDropped) {
  HitList list;
  for (int i = HitList::capacity + 10; i > 0; --i) list.insert({float(i), std::uint32_t(i)});
  EXPECT_EQ(list.count, HitList::capacity);
  EXPECT_EQ(list.dropped, 10u);
  for (int i = 0; i < list.count; ++i) EXPECT_EQ(list.hits[i].t, float(i + 1));
  // Ties break by face index, so the order does not depend on the order of insertion.
  HitList ties;
  ties.insert({1.f, 7});
  ties.insert({1.f, 3});
  EXPECT_EQ(ties.hits[0].face, 3u);
}

// The register-resident accumulator of hit-free runs adds exactly what RayAccumulator adds
// (the four-lane path's results are tested against the scalar path through whole renders; this
// pins the accumulator itself), and says when the opacity reaches the threshold.
TEST(Compositor, RunAccumulatorAddsBitwiseAsRayAccumulator) {
  std::uint32_t state = 12345u;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) / float(1u << 24);
  };
  for (int ray = 0; ray < 200; ++ray) {
    RayAccumulator ref;
    ref.color = {next() * 0.1f, next() * 0.1f, next() * 0.1f};
    ref.alpha = next() * 0.2f;
    RunAccumulator run(ref);
    const float stop_at = 0.5f + 0.5f * next();
    for (int sample = 0; sample < 40; ++sample) {
      const glm::vec4 c(next(), next(), next(), next() * 0.3f);
      ref.add(glm::vec3(c), c.a);
      const bool stopped = run.add(c, stop_at);
      const RayAccumulator got = run.result();
      ASSERT_EQ(got.color.r, ref.color.r);
      ASSERT_EQ(got.color.g, ref.color.g);
      ASSERT_EQ(got.color.b, ref.color.b);
      ASSERT_EQ(got.alpha, ref.alpha);
      ASSERT_EQ(stopped, !(ref.alpha < stop_at));
    }
  }
}

// Early termination closes a ray with its mean colour: colour / alpha, alpha 1.
TEST(Compositor, TerminationClosesWithTheMeanColour) {
  CompositeParams p;
  p.ert_threshold = 0.9f;
  RayAccumulator acc;
  acc.color = {0.45f, 0.3f, 0.15f};
  acc.alpha = 0.6f;
  EXPECT_FALSE(compositing::terminates(acc, p));
  EXPECT_EQ(acc.alpha, 0.6f);
  acc.alpha = 0.9f;
  acc.color = {0.45f, 0.3f, 0.18f};
  ASSERT_TRUE(compositing::terminates(acc, p));
  EXPECT_FLOAT_EQ(acc.color.r, 0.5f);
  EXPECT_FLOAT_EQ(acc.color.g, 0.3f / 0.9f);
  EXPECT_FLOAT_EQ(acc.color.b, 0.2f);
  EXPECT_EQ(acc.alpha, 1.f);
  p.ert_mean_fill = false;
  acc.color = {0.45f, 0.3f, 0.18f};
  acc.alpha = 0.95f;
  ASSERT_TRUE(compositing::terminates(acc, p));
  EXPECT_EQ(acc.alpha, 0.95f);  // left as it is
}

// With a table constant over all values, pre-integration has nothing to integrate: every
// segment is the point sample's colour at the corrected opacity of its length, so both modes
// give the same image (to float rounding) through a volume with surfaces splitting segments.
TEST(Compositor, PreintegratedConstantTableIsPointSampling) {
  Scene scene = make_demo_scene();
  scene.transfer_function.opacity_unit_distance_mm = 1.0;
  scene.transfer_function.points = {{-1000.0, {0.8f, 0.6f, 0.4f, 0.02f}}, {3000.0, {0.8f, 0.6f, 0.4f, 0.02f}}};
  Camera cam;
  cam.width = cam.height = 48;
  cam.azimuth_deg = 30.0;
  cam.elevation_deg = 15.0;
  for (const bool jitter : {false, true}) {
    RenderSettings s;
    s.ert_threshold = 1.0;
    s.jitter = jitter;
    Image point, pre;
    ASSERT_TRUE(render(scene, cam, s, point).ok());
    s.classify = SegmentClassification::preintegrated;
    ASSERT_TRUE(render(scene, cam, s, pre).ok());
    double worst = 0.0, alpha_sum = 0.0;
    for (std::size_t i = 0; i < point.pixels.size(); ++i) {
      for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(point.pixels[i][c] - pre.pixels[i][c])));
      alpha_sum += point.pixels[i].a;
    }
    EXPECT_GT(alpha_sum, 100.0);  // the volume is visible, not an empty frame
    EXPECT_LT(worst, 2e-5) << (jitter ? "jitter" : "fixed phase");
  }
}

// The per-pixel phase is a function of the pixel alone, in [0, 1), and spreads evenly: its
// mean over a tile is 1/2 and neighbours differ (no flat patches that would keep rings).
TEST(Compositor, SamplingPhaseIsDeterministicUniformAndVaried) {
  double sum = 0.0;
  int same_as_left = 0;
  const int n = 64;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float f = sampling_phase(x, y);
      ASSERT_GE(f, 0.f);
      ASSERT_LT(f, 1.f);
      ASSERT_EQ(f, sampling_phase(x, y));
      sum += f;
      if (x > 0 && std::abs(f - sampling_phase(x - 1, y)) < 0.02f) ++same_as_left;
    }
  EXPECT_NEAR(sum / double(n * n), 0.5, 0.02);
  EXPECT_LT(same_as_left, n * n / 25);  // 0.02 apart by chance: 4 % of uniform pairs
  // Bitwise reproducible renders: the same frame twice.
  RenderSettings s;
  s.jitter = true;
  Camera cam;
  cam.width = cam.height = 32;
  Image a, b;
  ASSERT_TRUE(render(make_demo_scene(), cam, s, a).ok());
  ASSERT_TRUE(render(make_demo_scene(), cam, s, b).ok());
  EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)), 0);
}

// Rays taken several at a time (composite_volumes: interleaved, each a chain of steps) give bitwise the accumulators and exactly the counts of composite_volume ray by ray: for
// every voxel type (four-lane and scalar), flat and shaded, with and without empty-space
// skipping, with early termination, phases, empty spans and rays with surface hits among them
// (before, inside and after the volume, translucent and opaque).
TEST(Compositor, InterleavedRaysAreBitwiseOneRayAtATime) {
  const Scene ct = make_demo_scene();
  const auto& hu = std::get<std::vector<std::int16_t>>(ct.volume->voxels);
  std::vector<std::pair<std::string, Volume>> volumes = {{"int16", *ct.volume}};
  Volume u16 = *ct.volume, u8 = *ct.volume, f32 = *ct.volume;
  std::vector<std::uint16_t> v16(hu.size());
  std::vector<std::uint8_t> v8(hu.size());
  for (std::size_t i = 0; i < hu.size(); ++i) {
    v16[i] = std::uint16_t(int(hu[i]) + 1024);
    v8[i] = std::uint8_t(std::clamp((int(hu[i]) + 1024) / 12, 0, 255));
  }
  u16.voxels = v16;
  u8.voxels = v8;
  f32.voxels = std::vector<float>(hu.begin(), hu.end());
  volumes.push_back({"uint16", u16});
  volumes.push_back({"uint8", u8});
  volumes.push_back({"float", f32});
  const glm::ivec3 dims = ct.volume->geometry.dims;
  std::uint32_t state = 777u;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) / float(1u << 24);
  };
  // Through the box between two random points on its faces' planes (some grazing, some short).
  std::vector<VolumeSpan> spans(150);
  for (std::size_t r = 0; r < spans.size(); ++r) {
    const glm::vec3 a(next() * float(dims.x), next() * float(dims.y), -0.5f);
    const glm::vec3 b(next() * float(dims.x), next() * float(dims.y), float(dims.z) - 0.5f);
    VolumeSpan& s = spans[r];
    s.origin_idx = r % 2 ? a : b;
    s.dir_idx = glm::normalize((r % 2 ? b : a) - s.origin_idx);
    s.dir_world = glm::normalize(glm::vec3(next() - 0.5f, next() - 0.5f, next() - 0.5f));
    s.t0 = 0.f;
    s.t1 = r % 37 == 5 ? -1.f : glm::length(b - a) * (r % 5 == 0 ? 0.3f : 1.f);
    s.phase = r % 3 ? next() : 0.f;
  }
  std::vector<HitList> hits(spans.size());
  // Face 0 translucent, face 1 nearly opaque (it terminates the ray at once).
  std::vector<glm::vec4> mesh_rgba = {{0.2f, 0.6f, 1.f, 0.4f}, {0.9f, 0.8f, 0.1f, 0.995f}};
  std::vector<std::uint32_t> mesh_of_face = {0, 1};
  std::vector<glm::vec3> face_normal = {{0.f, 0.f, 1.f}, {0.f, 1.f, 0.f}};
  for (std::size_t r = 7; r < spans.size(); r += 11) hits[r].insert({spans[r].t1 * 0.4f, 0});
  // Surfaces around the volume (a head surface around a brain): before the entry, after the exit,
  // at the exit, several inside; some rays stopped by an opaque face before the volume or in it.
  for (std::size_t r = 2; r < spans.size(); r += 4) {
    const float t1 = std::max(spans[r].t1, 1.f);
    hits[r].insert({-2.f - next(), 0});
    if (r % 3 == 0) hits[r].insert({t1 + next(), 0});
    if (r % 5 == 2) hits[r].insert({t1, 0});
    if (r % 7 == 3) {
      hits[r].insert({t1 * 0.25f, 0});
      hits[r].insert({t1 * 0.5f, 0});
      hits[r].insert({t1 * 0.5f + 0.01f, 0});
    }
    if (r % 9 == 6) hits[r].insert({-1.f, 1});
    if (r % 13 == 10) hits[r].insert({t1 * 0.7f, 1});
  }
  int compared = 0;
  for (const auto& entry : volumes) {
    // Not a structured binding: clang 14 (CI's sanitizer stage) cannot capture one in a lambda.
    const std::string& what = entry.first;
    const Volume& volume = entry.second;
    with_voxel_type(&volume, [&](auto voxel) {
      using Voxel = typename decltype(voxel)::type;
      const VolumeSampler<Voxel> sampler(volume);
      TransferFunction tf = ct.transfer_function;
      if (what == "uint16") for (auto& pt : tf.points) pt.value += 1024.0;
      if (what == "uint8") tf.points = {{80.0, {0, 0, 0, 0}}, {95.0, {0.9f, 0.6f, 0.5f, 0.05f}},
                                        {110.0, {1, 0.8f, 0.7f, 0.3f}}, {200.0, {1, 1, 1, 0.9f}}};
      const ClassificationLut lut(tf, 0.5);
      EmptySpaceCache cache;
      const EmptySpaceView ess = view_of(cache.get(volume, nullptr, lut, nullptr));
      const TableModel<Voxel> model{&sampler, &lut};
      for (const bool shading : {false, true})
        for (const bool skipping : {true, false})
          for (const float ert : {0.99f, 0.6f}) {
            CompositeParams p;
            p.lut = &lut;
            p.mesh_rgba = mesh_rgba.data();
            p.mesh_of_face = mesh_of_face.data();
            p.face_normal = face_normal.data();
            p.step_mm = 0.7f;
            p.ert_threshold = ert;
            p.ess = skipping ? &ess : nullptr;
            p.shading = shading;
            CompositeCounters one, many;
            std::vector<RayAccumulator> want(spans.size()), got(spans.size());
            for (std::size_t r = 0; r < spans.size(); ++r) want[r] = composite_volume(&model, spans[r], hits[r], p, one);
            composite_volumes(&model, spans.data(), hits.data(), int(spans.size()), p, many, got.data());
            EXPECT_EQ(std::memcmp(want.data(), got.data(), want.size() * sizeof(RayAccumulator)), 0)
                << what << " shading " << shading << " skipping " << skipping << " ert " << ert;
            EXPECT_EQ(many.samples, one.samples) << what;
            EXPECT_EQ(many.samples_skipped, one.samples_skipped) << what;
            EXPECT_EQ(many.rays_terminated_early, one.rays_terminated_early) << what;
            EXPECT_GT(one.samples, 1000u) << what;
            if (ert < 0.9f) {
              EXPECT_GT(one.rays_terminated_early, 10u) << what;
            }
            ++compared;
          }
      return 0;
    });
  }
  EXPECT_EQ(compared, 32);
}

}  // namespace
}  // namespace rvx
