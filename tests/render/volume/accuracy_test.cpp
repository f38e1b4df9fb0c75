// Sampling accuracy against analytic answers: a homogeneous sphere and slab with opacity a per
// mm, whose exact pixel opacity along a chord of length L is 1 - (1 - a)^L.
//
// Midpoint classification of segments of step s counts a whole segment in or out at each
// boundary, so the composited path length is within s of L (plus the boundary's own position
// error e, from the field's interpolation and the table's 0.02-wide step). The opacity error of
// a pixel is therefore bounded by the opacity change over L -/+ (s + 2e).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "render/caster.h"
#include "render/volume/compositor.h"
#include "render/test_scenes.h"

namespace rvx {
namespace {

using testing::field_volume;
using testing::inside_table;
using testing::path_opacity;

constexpr double kA = 0.05;  // opacity per mm
const glm::dvec3 kCenter(0.3, -0.2, 0.1);
constexpr double kRadius = 18.0;

Scene sphere_scene() {
  Scene s;
  s.volume = field_volume(48, [](const glm::dvec3& p) { return float(kRadius - glm::length(p - kCenter)); });
  s.transfer_function = inside_table(float(kA));
  return s;
}

// Chord of a ray through the sphere.
double sphere_chord(const Ray& r, double& t_in) {
  const glm::dvec3 w = kCenter - r.origin;
  const double along = glm::dot(w, r.dir);
  const double d2 = glm::dot(w, w) - along * along;
  if (d2 >= kRadius * kRadius) return 0.0;
  const double half = std::sqrt(kRadius * kRadius - d2);
  t_in = along - half;
  return 2.0 * half;
}

Camera test_camera(double az, double el, int size = 64) {
  Camera c;
  c.width = c.height = size;
  c.azimuth_deg = az;
  c.elevation_deg = el;
  return c;
}

struct ErrorStats {
  // max/mean over rays meeting the boundary at incidence cosine >= 0.3 (grazing rays carry the
  // field's interpolation error, which no step size removes); excess (error minus its bound) over all.
  double max_err = 0.0, mean_err = 0.0, max_excess = -1.0;
  int pixels = 0;
};

// Renders at `step` and compares each pixel's opacity with path_opacity(chord(ray)).
// `incidence(ray, L)`: cosine between the ray and the boundary normal where it crosses.
template <class Chord, class Incidence>
ErrorStats opacity_errors(const Scene& scene, const Camera& cam, double step, double boundary_err, Chord chord,
                          Incidence incidence) {
  RenderSettings rs;
  rs.step_mm = step;
  rs.ert_threshold = 1.0;
  Image img;
  auto st = render(scene, cam, rs, img);
  EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error());
  const BoundingSphere b = scene.bounds();
  const View view = make_view(cam, b.center, b.radius_mm);
  ErrorStats e;
  double sum = 0.0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const double L = chord(view.pixel_ray(x, y));
      if (L <= 0.0) continue;
      const double exact = path_opacity(kA, L);
      const double err = std::abs(double(img.at(x, y).a) - exact);
      // A field error e moves a boundary along the ray by e / cos(incidence).
      const double delta = step + 2.0 * boundary_err / std::max(incidence(view.pixel_ray(x, y), L), 1e-3);
      const double bound = std::max(path_opacity(kA, L + delta) - exact, exact - path_opacity(kA, L - delta)) + 1e-5;
      e.max_excess = std::max(e.max_excess, err - bound);
      if (incidence(view.pixel_ray(x, y), L) < 0.3) continue;
      e.max_err = std::max(e.max_err, err);
      sum += err;
      ++e.pixels;
    }
  e.mean_err = e.pixels ? sum / e.pixels : 0.0;
  return e;
}

const std::vector<double> kSteps = {4.0, 2.0, 1.0, 0.5, 0.25};

// opacity_errors at every step of kSteps: each within its bound over enough pixels, and both the
// largest and the mean error shrinking as the step shrinks.
template <class Chord, class Incidence>
std::vector<ErrorStats> errors_over_steps(const Scene& scene, const Camera& cam, double boundary_err,
                                          Chord chord, Incidence incidence) {
  std::vector<ErrorStats> errs;
  for (double s : kSteps) {
    errs.push_back(opacity_errors(scene, cam, s, boundary_err, chord, incidence));
    SCOPED_TRACE("step " + std::to_string(s));
    std::cout << "  step " << s << " mm: max opacity error " << errs.back().max_err << ", mean "
              << errs.back().mean_err << " over " << errs.back().pixels << " pixels\n";
    EXPECT_GT(errs.back().pixels, 300);
    EXPECT_LE(errs.back().max_excess, 0.0) << "max error " << errs.back().max_err;
  }
  for (std::size_t i = 1; i < errs.size(); ++i) {
    EXPECT_LT(errs[i].max_err, errs[i - 1].max_err) << "step " << kSteps[i];
    EXPECT_LT(errs[i].mean_err, errs[i - 1].mean_err) << "step " << kSteps[i];
  }
  return errs;
}

TEST(Accuracy, SphereOpacityWithinBoundAndShrinksWithStep) {
  const Scene scene = sphere_scene();
  const Camera cam = test_camera(20.0, 10.0);
  // Boundary error in the field: trilinear interpolation of the distance field (about h^2/(4R)
  // = 0.014 mm for 1 mm voxels) plus the table's half-width 0.01 mm.
  const double e = 0.03;
  const std::vector<ErrorStats> errs = errors_over_steps(scene, cam, e, [](const Ray& r) {
    double t_in;
    return sphere_chord(r, t_in);
  }, [](const Ray&, double L) { return L / (2.0 * kRadius); });
  // Away from grazing chords, a quarter-voxel step is accurate to well under 1 %.
  EXPECT_LT(errs.back().mean_err, 0.005);
}

TEST(Accuracy, SlabOpacityWithinBoundAndShrinksWithStep) {
  constexpr double z0 = -5.3, z1 = 4.7;
  Scene scene;
  scene.volume = field_volume(48, [](const glm::dvec3& p) { return float(std::min(p.z - z0, z1 - p.z)); });
  scene.transfer_function = inside_table(float(kA));
  const Camera cam = test_camera(25.0, 50.0);
  // The ray's part inside both the slab and the volume box [-24, 24]^3 (the box cuts exactly).
  auto chord = [&](const Ray& r) {
    double t0 = -1e300, t1 = 1e300;
    for (int a = 0; a < 3; ++a) {
      if (r.dir[a] == 0.0) continue;
      double lo = (-24.0 - r.origin[a]) / r.dir[a], hi = (24.0 - r.origin[a]) / r.dir[a];
      if (lo > hi) std::swap(lo, hi);
      t0 = std::max(t0, lo);
      t1 = std::min(t1, hi);
    }
    double s0 = (z0 - r.origin.z) / r.dir.z, s1 = (z1 - r.origin.z) / r.dir.z;
    if (s0 > s1) std::swap(s0, s1);
    return std::max(0.0, std::min(t1, s1) - std::max(t0, s0));
  };
  errors_over_steps(scene, cam, 0.015, chord, [](const Ray& r, double) { return std::abs(r.dir.z); });
}

TEST(Accuracy, TranslucentMeshInsideSphereCompositesInOrder) {
  constexpr double ym = 4.0, o = 0.5, step = 0.25, e = 0.03;
  Scene scene = sphere_scene();
  scene.transfer_function = inside_table(float(kA), {1.f, 0.f, 0.f});
  TriangleMesh quad;
  // Off-centre so that no pixel's ray runs exactly along the shared diagonal (the inclusive
  // Badouel edge test reports such a ray on both triangles).
  quad.vertices = {{-21.3f, float(ym), -22.1f}, {22.7f, float(ym), -21.4f}, {21.9f, float(ym), 22.3f},
                   {-22.2f, float(ym), 21.6f}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  quad.rgba = {0.f, 1.f, 0.f, float(o)};
  scene.meshes.push_back(quad);
  const Camera cam = test_camera(0.0, 0.0);  // rays along +y, through the quad's plane
  RenderSettings rs;
  rs.step_mm = step;
  rs.ert_threshold = 1.0;
  Image img;
  ASSERT_TRUE(render(scene, cam, rs, img).ok());
  const BoundingSphere b = scene.bounds();
  const View view = make_view(cam, b.center, b.radius_mm);

  // Front part L1 (entry to the quad), the quad, back part L2.
  auto expected = [&](double L1, double L2) {
    const double T1 = 1.0 - path_opacity(kA, L1), T2 = 1.0 - path_opacity(kA, L2);
    return glm::dvec2((1 - T1) + T1 * (1 - o) * (1 - T2), T1 * o);  // red, green
  };
  int pixels = 0;
  double off_front = 0.0, off_behind = 0.0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Ray r = view.pixel_ray(x, y);
      double t_in = 0.0;
      const double L = sphere_chord(r, t_in);
      if (L < 8.0) continue;  // keep the quad well inside the chord
      const double y_in = r.origin.y + t_in * r.dir.y, y_out = y_in + L;
      if (!(y_in < ym - 2 && y_out > ym + 2)) continue;
      const double L1 = ym - y_in, L2 = y_out - ym;
      const glm::dvec2 want = expected(L1, L2);
      double tol = 1e-5;  // each sphere end may move by s/2 + e
      for (double d1 : {-1.0, 1.0})
        for (double d2 : {-1.0, 1.0}) {
          const glm::dvec2 moved = expected(L1 + d1 * (step / 2 + e), L2 + d2 * (step / 2 + e));
          tol = std::max({tol, std::abs(moved.x - want.x), std::abs(moved.y - want.y)});
        }
      const glm::vec4 got = img.at(x, y);
      EXPECT_NEAR(got.r, want.x, tol + 1e-5) << x << "," << y;
      EXPECT_NEAR(got.g, want.y, tol + 1e-5) << x << "," << y;
      EXPECT_NEAR(got.b, 0.0, 1e-6);
      // What the wrong orders would give: the quad in front of, or behind, the whole chord.
      const double T = 1.0 - path_opacity(kA, L);
      off_front += std::abs(got.g - o);
      off_behind += std::abs(got.g - T * o);
      ++pixels;
    }
  ASSERT_GT(pixels, 200);
  EXPECT_GT(off_front / pixels, 0.1);
  EXPECT_GT(off_behind / pixels, 0.05);
}

// One ray through a homogeneous volume, 3 segments of 1 mm, a surface hit 1/4 into the middle
// one: the split parts get 1 - (1 - O)^(1/4) and 1 - (1 - O)^(3/4).
TEST(Accuracy, SampleSplitByIntersectionGetsCorrectedOpacity) {
  Volume v;
  v.geometry.dims = {4, 4, 4};
  v.voxels = std::vector<float>(64, 1.f);
  const VolumeSampler<float> sampler(v);
  TransferFunction tf;
  tf.points = {{0.0, {1.f, 0.f, 0.f, 0.3f}}, {2.0, {1.f, 0.f, 0.f, 0.3f}}};
  const ClassificationLut lut(tf, 1.0);
  const glm::vec4 mesh_rgba(0.f, 0.f, 1.f, 0.4f);
  const std::uint32_t mesh_of_face = 0;
  CompositeParams p;
  p.lut = &lut;
  p.mesh_rgba = &mesh_rgba;
  p.mesh_of_face = &mesh_of_face;
  p.step_mm = 1.f;
  p.ert_threshold = 1.f;
  VolumeSpan span;
  span.origin_idx = {1.5f, 1.5f, 0.f};
  span.dir_idx = {0.f, 0.f, 1.f};
  span.t0 = 0.f;
  span.t1 = 3.f;
  HitList hits;
  hits.insert({1.25f, 0});

  const double O = 0.3, m = 0.4;
  // Hand-composited front to back: (colour, opacity) pairs.
  auto run = [](std::vector<std::pair<glm::dvec3, double>> parts) {
    glm::dvec3 c(0.0);
    double a = 0.0;
    for (auto& [rgb, op] : parts) {
      c += (1 - a) * op * rgb;
      a += (1 - a) * op;
    }
    return glm::dvec4(c, a);
  };
  const glm::dvec3 red(1, 0, 0), blue(0, 0, 1);
  const glm::dvec4 corrected = run({{red, O}, {red, 1 - std::pow(1 - O, 0.25)}, {blue, m},
                                    {red, 1 - std::pow(1 - O, 0.75)}, {red, O}});
  const glm::dvec4 naive = run({{red, O}, {blue, m}, {red, O}, {red, O}});  // hit before the midpoint

  CompositeCounters counters;
  RayAccumulator acc = composite_ray(&sampler, span, hits, p, counters);
  EXPECT_NEAR(acc.color.r, corrected.r, 1e-6);
  EXPECT_NEAR(acc.color.b, corrected.b, 1e-6);
  EXPECT_NEAR(acc.alpha, corrected.a, 1e-6);
  EXPECT_EQ(counters.samples, 3u);

  p.opacity_correction = false;
  acc = composite_ray(&sampler, span, hits, p, counters);
  EXPECT_NEAR(acc.color.r, naive.r, 1e-6);
  EXPECT_NEAR(acc.color.b, naive.b, 1e-6);
  EXPECT_NEAR(acc.alpha, naive.a, 1e-6);

  // An invisible surface leaves a homogeneous medium's opacity untouched only with correction.
  const glm::vec4 clear(0.f, 0.f, 1.f, 0.f);
  p.mesh_rgba = &clear;
  p.opacity_correction = true;
  acc = composite_ray(&sampler, span, hits, p, counters);
  EXPECT_NEAR(acc.alpha, 1.0 - std::pow(1 - O, 3.0), 1e-6);
}

}  // namespace
}  // namespace rvx
