// Pre-integrated classification against analytic answers: constant tables, linear ramps (of
// colour, and of opacity, whose extinction integral has a closed form), a narrow band crossed
// inside one segment, the split-segment and length identities, exact transparency, and a ray
// composited from segments against a fine point-sampled ray.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "render/volume/classification_lut.h"
#include "render/volume/preintegration.h"

namespace rvx {
namespace {

TransferFunction table(std::vector<ControlPoint> points, double unit_mm = 1.0) {
  TransferFunction tf;
  tf.opacity_unit_distance_mm = unit_mm;
  tf.points = std::move(points);
  return tf;
}

// Integral of the extinction -ln(1 - a(v)) over [v1, v2] for a piecewise-linear opacity a(v),
// in closed form per piece: with a linear in v, the integral over a piece is
// w / (a1 - a0) * [F(a)] with F(a) = (1 - a) ln(1 - a) + a (F' = -ln(1 - a)).
double exact_extinction_integral(const TransferFunction& tf, double v1, double v2) {
  auto F = [](double a) { return a >= 1.0 ? 1.0 : (1.0 - a) * std::log1p(-a) + a; };
  auto tau = [](double a) { return -std::log1p(-a); };
  if (v2 < v1) return -exact_extinction_integral(tf, v2, v1);
  double sum = 0.0;
  const auto& p = tf.points;
  // Constant ends.
  if (v1 < p.front().value) sum += tau(p.front().rgba.a) * (std::min(v2, p.front().value) - v1);
  if (v2 > p.back().value) sum += tau(p.back().rgba.a) * (v2 - std::max(v1, p.back().value));
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double x0 = p[i].value, x1 = p[i + 1].value;
    const double lo = std::max(v1, x0), hi = std::min(v2, x1);
    if (!(hi > lo)) continue;
    const double a0 = p[i].rgba.a, a1 = p[i + 1].rgba.a;
    auto a_at = [&](double v) { return a0 + (a1 - a0) * (v - x0) / (x1 - x0); };
    if (std::abs(a1 - a0) < 1e-12) {
      sum += tau(a0) * (hi - lo);
    } else {
      sum += (x1 - x0) / (a1 - a0) * (F(a_at(hi)) - F(a_at(lo)));
    }
  }
  return sum / tf.opacity_unit_distance_mm;
}

double exact_alpha(const TransferFunction& tf, double vf, double vb, double length_mm) {
  if (vf == vb) return 1.0 - std::pow(1.0 - double(tf.evaluate(vf).a), length_mm / tf.opacity_unit_distance_mm);
  return 1.0 - std::exp(-length_mm * exact_extinction_integral(tf, vf, vb) / (vb - vf));
}

// Emission-absorption along a segment whose value runs linearly from vf to vb, by compositing
// n point samples of the table itself (midpoints of n equal parts): the reference the
// pre-integrated colour approximates (it includes self-attenuation).
glm::vec4 fine_composite(const TransferFunction& tf, double vf, double vb, double length_mm, int n) {
  glm::dvec3 color(0.0);
  double alpha = 0.0;
  const double part = length_mm / n;
  for (int i = 0; i < n; ++i) {
    const double v = vf + (vb - vf) * (i + 0.5) / n;
    const glm::vec4 c = tf.evaluate(v);
    const double a = 1.0 - std::pow(1.0 - double(c.a), part / tf.opacity_unit_distance_mm);
    color += (1.0 - alpha) * a * glm::dvec3(glm::vec3(c));
    alpha += (1.0 - alpha) * a;
  }
  return glm::vec4(glm::vec3(color), float(alpha));
}

TEST(PreIntegration, ConstantTableGivesTheCorrectedOpacityOfAnyLength) {
  const glm::vec4 c(0.2f, 0.5f, 0.9f, 0.3f);
  const PreIntegrationTable t(table({{0.0, c}, {100.0, c}}, 2.0));
  for (float vf : {-50.f, 0.f, 37.f, 100.f, 400.f})
    for (float vb : {-20.f, 10.f, 37.f, 99.f, 1000.f})
      for (float len : {0.01f, 0.5f, 1.f, 3.f}) {
        const glm::vec4 s = t.segment(vf, vb, len);
        EXPECT_NEAR(s.a, 1.0 - std::pow(1.0 - 0.3, len / 2.0), 2e-6) << vf << " " << vb << " " << len;
        EXPECT_NEAR(s.r, 0.2f, 1e-5f);
        EXPECT_NEAR(s.g, 0.5f, 1e-5f);
        EXPECT_NEAR(s.b, 0.9f, 1e-5f);
      }
}

TEST(PreIntegration, ColourRampAtConstantOpacityGivesTheMeanColour) {
  // Extinction constant, colour linear in the value: the segment's colour is the colour at the
  // mean value, (c(vf) + c(vb)) / 2, whatever the length.
  const TransferFunction tf = table({{0.0, {0.f, 1.f, 0.2f, 0.1f}}, {200.0, {1.f, 0.f, 0.6f, 0.1f}}});
  const PreIntegrationTable t(tf);
  for (auto [vf, vb] : {std::pair{10.f, 190.f}, {150.f, 20.f}, {0.f, 200.f}, {99.f, 101.f}}) {
    const glm::vec4 s = t.segment(vf, vb, 2.f);
    const glm::vec4 mean = tf.evaluate(0.5 * (double(vf) + double(vb)));
    EXPECT_NEAR(s.r, mean.r, 1e-5f);
    EXPECT_NEAR(s.g, mean.g, 1e-5f);
    EXPECT_NEAR(s.b, mean.b, 1e-5f);
    EXPECT_NEAR(s.a, 1.0 - std::pow(0.9, 2.0), 2e-6);
  }
}

TEST(PreIntegration, OpacityRampMatchesTheClosedFormIntegral) {
  const TransferFunction tf = table({{-100.0, {1.f, 1.f, 1.f, 0.f}}, {300.0, {1.f, 1.f, 1.f, 0.8f}}});
  const PreIntegrationTable t(tf);
  for (auto [vf, vb] : {std::pair{-100.f, 300.f}, {0.f, 250.f}, {280.f, -50.f}, {-300.f, 500.f}, {100.f, 100.5f}})
    for (float len : {0.25f, 1.f, 4.f}) {
      const double want = exact_alpha(tf, vf, vb, len);
      EXPECT_NEAR(t.segment(vf, vb, len).a, want, 1e-6 + 1e-5 * want) << vf << " " << vb << " " << len;
    }
}

TEST(PreIntegration, NarrowBandCrossedInsideOneSegment) {
  // The demo's kind of table: a 30-unit band of opacity 0.2 per mm with 2-unit ramps, nothing
  // elsewhere. A segment from 50 to 250 crosses it; its opacity is the band's share of the
  // path, whereas a point sample at the midpoint (150) would take the whole segment as band and
  // one at 100 or 200 would see nothing.
  const glm::vec3 red(1.f, 0.1f, 0.1f);
  const TransferFunction tf = table({{0.0, {red, 0.f}},
                                     {124.0, {red, 0.f}},
                                     {126.0, {red, 0.2f}},
                                     {154.0, {red, 0.2f}},
                                     {156.0, {red, 0.f}},
                                     {300.0, {red, 0.f}}});
  const PreIntegrationTable t(tf);
  for (float len : {0.5f, 1.f, 2.f}) {
    const glm::vec4 s = t.segment(50.f, 250.f, len);
    const double want = exact_alpha(tf, 50.0, 250.0, len);
    // 28 of 200 units in the band at 0.2 per mm and the two 2-unit ramps: 0.14-0.16 of the
    // length at 0.2 per mm.
    EXPECT_GT(want, 1.0 - std::pow(0.8, 0.14 * len));
    EXPECT_LT(want, 1.0 - std::pow(0.8, 0.16 * len));
    // The knots (every 0.073 units) sample the ramps' extinction -ln(1 - a) linearly.
    EXPECT_NEAR(s.a, want, 5e-5 * want);
    EXPECT_NEAR(s.r, red.r, 1e-5f);
    EXPECT_NEAR(s.g, red.g, 1e-5f);
    EXPECT_NEAR(s.b, red.b, 1e-5f);
  }
  // The same band crossed from the other side, and one that ends inside it.
  EXPECT_NEAR(t.segment(250.f, 50.f, 1.f).a, exact_alpha(tf, 250.0, 50.0, 1.0), 1e-6);
  EXPECT_NEAR(t.segment(140.f, 400.f, 1.f).a, exact_alpha(tf, 140.0, 400.0, 1.0), 1e-6);
}

TEST(PreIntegration, SplitSegmentsKeepTheWholeSegmentsOpacity) {
  // A surface hit at fraction f of a segment splits it into (vf, vm, f L) and (vm, vb, (1-f) L)
  // with vm on the line between the ends: the parts' transmittances multiply to the whole's.
  const TransferFunction tf = table({{-1000.0, {0.f, 0.f, 0.f, 0.f}},
                                     {-100.0, {0.8f, 0.6f, 0.4f, 0.02f}},
                                     {130.0, {1.f, 0.2f, 0.1f, 0.3f}},
                                     {160.0, {1.f, 0.2f, 0.1f, 0.0f}},
                                     {1000.0, {1.f, 1.f, 1.f, 0.6f}}});
  const PreIntegrationTable t(tf);
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> value(-1200.f, 1200.f), frac(0.f, 1.f), len(0.05f, 4.f);
  for (int i = 0; i < 2000; ++i) {
    const float vf = value(rng), vb = value(rng), f = frac(rng), L = len(rng);
    const float vm = vf + (vb - vf) * f;
    const double whole = 1.0 - t.segment(vf, vb, L).a;
    const double parts = (1.0 - t.segment(vf, vm, f * L).a) * (1.0 - t.segment(vm, vb, (1.f - f) * L).a);
    EXPECT_NEAR(parts, whole, 2e-5 + 1e-4 * (1.0 - whole)) << vf << " " << vb << " " << f << " " << L;
  }
}

TEST(PreIntegration, LengthEnterAsOpacityCorrection) {
  // For the same ends, opacity of length L = 1 - (1 - opacity of length s)^(L / s).
  const TransferFunction tf = table({{0.0, {1.f, 1.f, 1.f, 0.f}}, {50.0, {1.f, 1.f, 1.f, 0.4f}}, {100.0, {1.f, 1.f, 1.f, 0.05f}}});
  const PreIntegrationTable t(tf);
  for (auto [vf, vb] : {std::pair{10.f, 90.f}, {60.f, 61.f}, {-5.f, 30.f}}) {
    const double a_s = t.segment(vf, vb, 0.5f).a;
    for (float L : {0.1f, 0.37f, 1.f, 2.5f})
      EXPECT_NEAR(t.segment(vf, vb, L).a, 1.0 - std::pow(1.0 - a_s, L / 0.5), 2e-6);
  }
}

TEST(PreIntegration, TransparentRangesGiveExactlyZero) {
  const TransferFunction tf = table({{0.0, {1.f, 1.f, 1.f, 0.f}},
                                     {100.0, {1.f, 1.f, 1.f, 0.f}},
                                     {110.0, {1.f, 1.f, 1.f, 0.5f}},
                                     {120.0, {1.f, 1.f, 1.f, 0.f}},
                                     {200.0, {1.f, 1.f, 1.f, 0.f}}});
  const PreIntegrationTable t(tf);
  const ClassificationLut lut(tf, 0.5);
  for (auto [vf, vb] : {std::pair{0.f, 99.f}, {-500.f, 50.f}, {121.f, 199.f}, {130.f, 5000.f}, {42.f, 42.f}}) {
    EXPECT_EQ(t.segment(vf, vb, 1.f), glm::vec4(0.f)) << vf << " " << vb;
    EXPECT_TRUE(t.transparent(std::min(vf, vb), std::max(vf, vb)));
    EXPECT_TRUE(lut.transparent(std::min(vf, vb), std::max(vf, vb)));
  }
  // A range touching the band is not transparent, and its segments are not empty.
  for (auto [vf, vb] : {std::pair{0.f, 101.f}, {119.f, 150.f}, {105.f, 105.f}}) {
    EXPECT_GT(t.segment(vf, vb, 1.f).a, 0.f) << vf << " " << vb;
    EXPECT_FALSE(t.transparent(std::min(vf, vb), std::max(vf, vb)));
    EXPECT_FALSE(lut.transparent(std::min(vf, vb), std::max(vf, vb)));
  }
}

TEST(PreIntegration, TableAndPointLookupAgreeOnTransparencyNearABandEdge) {
  // Values within half a knot of the first opaque knot: the point lookup may read the
  // transparent neighbour, the pre-integrated one interpolates towards the opaque knot. The
  // transparency test used for empty-space skipping must say "not transparent" for both.
  const TransferFunction tf = table({{0.0, {1.f, 1.f, 1.f, 0.f}}, {100.0, {1.f, 1.f, 1.f, 0.f}}, {101.0, {1.f, 1.f, 1.f, 1.f}}, {409.5, {1.f, 1.f, 1.f, 1.f}}});
  const PreIntegrationTable t(tf);
  const ClassificationLut lut(tf, 1.0);
  for (float v = 99.f; v < 101.5f; v += 0.01f) {
    const bool pre_empty = t.segment(v, v, 1.f).a == 0.f;
    if (!pre_empty) {
      EXPECT_FALSE(lut.transparent(v, v)) << v;
    }
    if (!(lut.lookup(v).a == 0.f)) {
      EXPECT_FALSE(t.transparent(v, v)) << v;
    }
  }
}

TEST(PreIntegration, SelfAttenuationErrorStaysWithinItsBound) {
  // A colour change across a dense segment: the 1D-integral colour neglects that the segment's
  // front hides its back. Against fine compositing of the same linear path the error stays
  // below alpha / 2 of the colour change, and the opacity is exact.
  const TransferFunction tf = table({{0.0, {1.f, 0.f, 0.f, 0.6f}}, {100.0, {0.f, 0.f, 1.f, 0.6f}}});
  const PreIntegrationTable t(tf);
  for (float L : {0.2f, 1.f, 3.f}) {
    const glm::vec4 s = t.segment(0.f, 100.f, L);
    const glm::vec4 ref = fine_composite(tf, 0.0, 100.0, L, 20000);
    EXPECT_NEAR(s.a, ref.a, 1e-4);
    const double bound = 0.5 * s.a;  // colour change 1 in r and b
    EXPECT_LE(std::abs(s.a * s.r - ref.r), bound * s.a + 1e-4) << L;
    EXPECT_LE(std::abs(s.a * s.b - ref.b), bound * s.a + 1e-4) << L;
    // The front (red) is seen more than the back.
    EXPECT_GT(ref.r, ref.b);
  }
}

TEST(PreIntegration, SegmentsAlongARayConvergeToTheFineReference) {
  // A ray through a smooth value profile v(t) = 1000 sin(t / 7), crossing the narrow band many
  // times: pre-integrated segments of 1 mm (values linear between their ends) against point
  // sampling the same piecewise-linear profile at 1/256 mm.
  const TransferFunction tf = table({{-1000.0, {0.f, 0.f, 0.f, 0.f}},
                                     {120.0, {1.f, 0.2f, 0.1f, 0.f}},
                                     {125.0, {1.f, 0.2f, 0.1f, 0.1f}},
                                     {155.0, {1.f, 0.2f, 0.1f, 0.1f}},
                                     {160.0, {0.9f, 0.9f, 0.8f, 0.f}},
                                     {1000.0, {1.f, 1.f, 1.f, 0.05f}}});
  const PreIntegrationTable t(tf);
  auto v_at = [](double t) { return 1000.0 * std::sin(t / 7.0); };
  const double length = 60.0, s = 1.0;
  glm::dvec3 pre_c(0.0), ref_c(0.0);
  double pre_a = 0.0, ref_a = 0.0;
  for (double t0 = 0.0; t0 < length; t0 += s) {
    const double vf = v_at(t0), vb = v_at(t0 + s);
    const glm::vec4 seg = t.segment(float(vf), float(vb), float(s));
    pre_c += (1.0 - pre_a) * double(seg.a) * glm::dvec3(glm::vec3(seg));
    pre_a += (1.0 - pre_a) * double(seg.a);
    const glm::vec4 fine = fine_composite(tf, vf, vb, s, 256);
    ref_c += (1.0 - ref_a) * glm::dvec3(glm::vec3(fine));
    ref_a += (1.0 - ref_a) * double(fine.a);
  }
  EXPECT_GT(ref_a, 0.3);
  EXPECT_NEAR(pre_a, ref_a, 2e-3);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(pre_c[c], ref_c[c], 4e-3) << c;
}

TEST(PreIntegration, BadValuesGiveFiniteResults) {
  const TransferFunction tf = table({{0.0, {1.f, 1.f, 1.f, 0.1f}}, {10.0, {0.f, 1.f, 1.f, 0.9f}}});
  const PreIntegrationTable t(tf);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (float a : {nan, inf, -inf, 5.f, 1e30f})
    for (float b : {nan, inf, -inf, 5.f, -1e30f}) {
      const glm::vec4 s = t.segment(a, b, 1.f);
      for (int c = 0; c < 4; ++c) EXPECT_TRUE(std::isfinite(s[c])) << a << " " << b;
      EXPECT_GE(s.a, 0.f);
      EXPECT_LE(s.a, 1.f);
    }
}

TEST(PreIntegration, OpacityOneIsCapped) {
  // Opacity 1 per unit has infinite extinction; it is capped at a transmittance of 1e-6 per unit.
  const TransferFunction tf = table({{0.0, {1.f, 1.f, 1.f, 1.f}}, {1.0, {1.f, 1.f, 1.f, 1.f}}});
  const PreIntegrationTable t(tf);
  EXPECT_NEAR(t.segment(0.f, 1.f, 1.f).a, 1.0 - 1e-6, 1e-7);  // float resolution near 1
  EXPECT_NEAR(t.segment(0.f, 1.f, 0.5f).a, 1.0 - 1e-3, 1e-7);
}

TEST(PreIntegration, CacheRebuildsOnlyWhenTheClassificationChanges) {
  PreIntegrationCache cache;
  TransferFunction tf = table({{0.0, {1.f, 0.f, 0.f, 0.f}}, {100.0, {1.f, 1.f, 1.f, 0.5f}}});
  const PreIntegrationTable* first = &cache.table(tf);
  cache.table(tf);
  EXPECT_EQ(cache.table_builds, 1);
  EXPECT_EQ(&cache.table(tf), first);
  tf.points[1].rgba.g = 0.5f;  // a colour change
  const glm::vec4 s = cache.table(tf).segment(100.f, 100.f, 1.f);
  EXPECT_EQ(cache.table_builds, 2);
  EXPECT_NEAR(s.g, 0.5f, 1e-6f);
  tf.opacity_unit_distance_mm = 2.0;
  cache.table(tf);
  EXPECT_EQ(cache.table_builds, 3);

  LabelTable labels;
  labels.labels.push_back({1, "scene", {1.f, 1.f, 1.f, 0.1f}, true, std::nullopt, true});
  labels.labels.push_back({2, "constant", {0.f, 1.f, 0.f, 0.3f}, true, std::nullopt, false});
  labels.labels.push_back({3, "hidden", {0.f, 0.f, 1.f, 0.9f}, false, std::nullopt, false});
  const LabelPreIntegration& lp = cache.labels(labels);
  cache.labels(labels);
  EXPECT_EQ(cache.label_builds, 1);
  const float a = 100.f;
  EXPECT_EQ(lp.segment(1, a, a, 1.f), cache.table(tf).segment(100.f, 100.f, 1.f));
  EXPECT_NEAR(lp.segment(2, a, a, 0.5f).a, 1.0 - std::pow(0.7, 0.5), 1e-6);  // corrected opacity
  EXPECT_EQ(lp.segment(2, a, a, 0.5f).g, 1.f);
  EXPECT_EQ(lp.segment(3, a, a, 1.f), glm::vec4(0.f));   // hidden
  EXPECT_EQ(lp.segment(40, a, a, 1.f), glm::vec4(0.f));  // not in the table
  labels.labels[1].rgba.a = 0.4f;
  cache.labels(labels);
  EXPECT_EQ(cache.label_builds, 2);
  tf.points[0].rgba.r = 0.5f;  // the scene table changes: "scene" labels point at the new one
  cache.table(tf);
  cache.labels(labels);
  EXPECT_EQ(cache.label_builds, 3);
}

}  // namespace
}  // namespace rvx
