// Beam-intersection highlighting on a homogeneous cube phantom, against answers computed here
// from the beam's pyramid by hand: which pixels' rays cross the beam inside the volume, the
// colour of a ray that runs inside it all the way, the mix of overlapping beams, an MLC
// aperture's area, and bitwise agreement of the surface methods and of the fast and reference
// compositing paths with beams.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "render/caster.h"
#include "render/test_scenes.h"
#include "scene/beam.h"
#include "scene/demo_scene.h"
#include "scene/scene.h"

namespace rvx {
namespace {

constexpr int kCube = 64;        // voxels of 1 mm: the cube spans [-32, 32]^3 mm
constexpr float kOpacity = 0.02f;  // per mm
constexpr double kSad = 1000.0;
constexpr int kPixels = 96;

// The homogeneous cube phantom: white, kOpacity per mm everywhere inside.
Scene cube_scene() {
  Scene scene;
  scene.volume = testing::field_volume(kCube, [](const glm::dvec3&) { return 1.f; });
  scene.transfer_function = testing::inside_table(kOpacity);
  scene.background = glm::vec3(0.f);
  return scene;
}

// A static HFS beam through the origin; only its anatomy tint drawn unless a test says so.
Beam beam(double gantry_deg, double x1, double x2, double y1, double y2) {
  Beam b;
  b.name = "B" + std::to_string(int(gantry_deg));
  BeamControlPoint cp;
  cp.gantry_deg = gantry_deg;
  cp.isocenter_mm = glm::dvec3(0.0);
  cp.x1_mm = x1;
  cp.x2_mm = x2;
  cp.y1_mm = y1;
  cp.y2_mm = y2;
  b.control_points.push_back(cp);
  b.show_surface = false;
  b.tint_strength = 0.5f;
  return b;
}

// The beam's frame written out by hand for HFS (docs/radiotherapy.md): gantry 0 has the source
// anterior (-y), X_b the patient's left (+x), Y_b the head (+z); gantry 90 has the source on the
// patient's left (+x) and X_b posterior (+y).
struct HandFrame {
  glm::dvec3 source, axis, ex, ey;
};
HandFrame hand_frame(double gantry_deg) {
  if (gantry_deg == 0.0) return {{0, -kSad, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
  if (gantry_deg == 90.0) return {{kSad, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  ADD_FAILURE() << "no hand frame for gantry " << gantry_deg;
  return {};
}

// One open rectangle of a field at the isocentre plane.
struct Rect {
  double x0, x1, y0, y1;
};

struct Rendered {
  Image image;
  View view;
};

// A part of a ray, t in [lo, hi].
struct Interval {
  double lo, hi;
  double length() const { return std::max(0.0, hi - lo); }
};

// The part of the ray inside the cube and, given a field `r` of the beam `f`, inside its
// divergent pyramid: the ray clipped by the cube's slabs and by the pyramid's four planes
// through the source, each a linear inequality in t.
Interval clip(const Ray& ray, const HandFrame* f = nullptr, const Rect* r = nullptr) {
  double lo = ray.t_min, hi = 1e300;
  auto keep = [&](double a, double b) {  // a + b t >= 0
    if (b == 0.0) {
      if (a < 0.0) hi = -1e300;
      return;
    }
    const double t = -a / b;
    if (b > 0.0) lo = std::max(lo, t);
    else hi = std::min(hi, t);
  };
  for (int k = 0; k < 3; ++k) {
    keep(ray.origin[k] + 0.5 * kCube, ray.dir[k]);
    keep(0.5 * kCube - ray.origin[k], -ray.dir[k]);
  }
  if (f && r) {
    const glm::dvec3 q = ray.origin - f->source;
    auto side = [&](const glm::dvec3& e, double edge, double sign) {  // sign (x SAD - edge depth) >= 0
      keep(sign * (glm::dot(q, e) * kSad - edge * glm::dot(q, f->axis)),
           sign * (glm::dot(ray.dir, e) * kSad - edge * glm::dot(ray.dir, f->axis)));
    };
    side(f->ex, r->x0, 1.0);
    side(f->ex, r->x1, -1.0);
    side(f->ey, r->y0, 1.0);
    side(f->ey, r->y1, -1.0);
  }
  return {lo, hi};
}

double length_inside(const Ray& ray, const HandFrame& f, const Rect& r) { return clip(ray, &f, &r).length(); }

// One closed piece of a beam: a field and the frame it is seen from.
struct Piece {
  HandFrame frame;
  Rect field;
};

// The pixel by hand: white tissue of kOpacity per mm through the cube, moved `strength` of the
// way to `rgb` where it lies inside any of the pieces (their union), composited front to back
// over a black background.
glm::dvec4 expected_colour(const Ray& ray, const std::vector<Piece>& pieces, const glm::dvec3& rgb, double strength) {
  const Interval cube = clip(ray);
  if (cube.length() <= 0.0) return glm::dvec4(0.0);
  std::vector<Interval> in;
  for (const Piece& p : pieces)
    if (const Interval i = clip(ray, &p.frame, &p.field); i.length() > 0.0) in.push_back(i);
  std::sort(in.begin(), in.end(), [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  glm::dvec3 c(0.0);
  double a = 0.0;
  auto add = [&](const glm::dvec3& colour, double length) {
    const double alpha = testing::path_opacity(kOpacity, length);
    c += (1.0 - a) * alpha * colour;
    a += (1.0 - a) * alpha;
  };
  const glm::dvec3 tinted = glm::dvec3(1.0) + strength * (rgb - glm::dvec3(1.0));
  double t = cube.lo;
  for (std::size_t k = 0; k < in.size();) {
    Interval merged = in[k++];
    while (k < in.size() && in[k].lo <= merged.hi) merged.hi = std::max(merged.hi, in[k++].hi);
    add(glm::dvec3(1.0), merged.lo - t);
    add(tinted, merged.length());
    t = merged.hi;
  }
  add(glm::dvec3(1.0), cube.hi - t);
  return glm::dvec4(c, a);
}

// Every pixel of `image` as expected_colour has it, within float rounding over ~100 samples.
void expect_colours(const Rendered& r, const std::vector<Piece>& pieces, const Beam& beam, const std::string& what) {
  int wrong = 0;
  for (int y = 0; y < kPixels; ++y)
    for (int x = 0; x < kPixels; ++x) {
      const glm::dvec4 want = expected_colour(r.view.pixel_ray(x, y), pieces, glm::dvec3(beam.color), beam.tint_strength);
      const glm::vec4 got = r.image.at(x, y);
      for (int c = 0; c < 4; ++c)
        if (std::abs(got[c] - want[c]) > 1e-4 && wrong++ < 5) {
          ADD_FAILURE() << what << ": pixel (" << x << ", " << y << ") channel " << c << " is " << got[c] << ", expected "
                        << want[c];
        }
    }
  EXPECT_EQ(wrong, 0) << what;
}

Rendered render_scene(const Scene& scene, Projection projection, double azimuth_deg,
                      SurfaceMethod method = SurfaceMethod::grid, IntersectTest test = IntersectTest::watertight,
                      bool reference = false, bool shading = false) {
  Camera cam;
  cam.width = cam.height = kPixels;
  cam.projection = projection;
  cam.azimuth_deg = azimuth_deg;
  RenderSettings s;
  s.method = method;
  s.intersect = test;
  s.ert_threshold = 1.0;
  s.classify = SegmentClassification::point;  // the reference path is point sampling
  s.reference_compositing = reference;
  s.shading = shading;
  s.threads = 2;
  Rendered out;
  auto st = render(scene, cam, s, out.image);
  EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error());
  // The caster's view, from the same bounds (the beam surfaces among the meshes included).
  const BoundingSphere b = scene.bounds();
  out.view = make_view(cam, b.center, b.radius_mm);
  return out;
}

bool bitwise_equal(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)) == 0;
}

// Pixels tinted: those that differ from the same scene with highlighting off.
std::vector<bool> tinted_pixels(Scene scene, Projection projection, double azimuth_deg,
                                IntersectTest test = IntersectTest::watertight) {
  const Rendered on = render_scene(scene, projection, azimuth_deg, SurfaceMethod::grid, test);
  for (Beam& b : scene.beams) b.highlight = false;
  const Rendered off = render_scene(scene, projection, azimuth_deg, SurfaceMethod::grid, test);
  std::vector<bool> tinted(on.image.pixels.size());
  for (std::size_t i = 0; i < tinted.size(); ++i) tinted[i] = on.image.pixels[i] != off.image.pixels[i];
  return tinted;
}

// Expected tint: rays with a part inside the beam's field within the cube. A pixel whose part
// is shorter than kMinPartMm would be ambiguous (a tint float rounding may lose); the test
// geometries have none, so every pixel is decided.
constexpr double kMinPartMm = 0.01;
struct Expected {
  std::vector<bool> tinted;
  int count = 0, ambiguous = 0;
  void add(std::size_t pixel, double part_mm) {
    const bool in = part_mm > 0.0;
    tinted[pixel] = in;
    count += in;
    ambiguous += in && part_mm < kMinPartMm;
  }
};
Expected expected_tint(const View& view, const HandFrame& f, const std::vector<Rect>& rects) {
  Expected e;
  e.tinted.resize(std::size_t(kPixels) * kPixels);
  for (int y = 0; y < kPixels; ++y)
    for (int x = 0; x < kPixels; ++x) {
      const Ray ray = view.pixel_ray(x, y);
      double len = 0.0;
      for (const Rect& r : rects) len = std::max(len, length_inside(ray, f, r));
      e.add(std::size_t(y) * kPixels + std::size_t(x), len);
    }
  return e;
}

void expect_same_pixels(const std::vector<bool>& got, const Expected& want, const std::string& what) {
  EXPECT_EQ(want.ambiguous, 0) << what << ": the geometry puts pixel centres on the field's edge";
  EXPECT_GT(want.count, 20) << what;
  int wrong = 0, got_count = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    got_count += got[i];
    if (got[i] != want.tinted[i] && wrong++ < 5) {
      ADD_FAILURE() << what << ": pixel (" << i % kPixels << ", " << i / kPixels << ") tinted " << got[i]
                    << ", expected " << want.tinted[i];
    }
  }
  EXPECT_EQ(wrong, 0) << what;
  EXPECT_EQ(got_count, want.count) << what;
}

Scene with_beams(std::vector<Beam> beams) {
  Scene scene = cube_scene();
  scene.beams = std::move(beams);
  update_beam_surfaces(scene);
  return scene;
}

TEST(BeamHighlight, AlongTheAxisExactlyTheProjectedFieldIsTinted) {
  // Asymmetric jaws, so a mirrored or turned field would fail. The anterior parallel view looks
  // along the gantry-0 beam (+y).
  const Rect field{-9.3, 17.1, -12.4, 6.7};
  const Scene scene = with_beams({beam(0, field.x0, field.x1, field.y0, field.y1)});
  const Rendered r = render_scene(scene, Projection::parallel, 0.0);
  const Expected want = expected_tint(r.view, hand_frame(0), {field});
  expect_colours(r, {{hand_frame(0), field}}, scene.beams[0], "along the axis");
  for (IntersectTest test : {IntersectTest::watertight, IntersectTest::badouel})
    expect_same_pixels(tinted_pixels(scene, Projection::parallel, 0.0, test), want,
                       std::string("along the axis, ") + to_string(test));
  // Parallel rays along the axis see the field at the cube's exit, magnified by (SAD + 32) / SAD.
  const double pixel_mm = glm::length(r.view.pixel_ray(1, 0).origin - r.view.pixel_ray(0, 0).origin);
  const double field_mm2 = (field.x1 - field.x0) * (field.y1 - field.y0) * std::pow((kSad + 32.0) / kSad, 2);
  const double perimeter_mm = 2.0 * ((field.x1 - field.x0) + (field.y1 - field.y0)) * (kSad + 32.0) / kSad;
  EXPECT_NEAR(want.count * pixel_mm * pixel_mm, field_mm2, perimeter_mm * pixel_mm);
}

TEST(BeamHighlight, AcrossTheAxisTheTintFollowsTheDivergentField) {
  // A gantry-90 beam (from the patient's left, travelling -x) seen from anterior: a trapezoid,
  // widening away from the source, clipped to the cube.
  const Rect field{-8.2, 11.9, -10.6, 13.3};
  const Scene scene = with_beams({beam(90, field.x0, field.x1, field.y0, field.y1)});
  for (Projection projection : {Projection::parallel, Projection::perspective}) {
    const Rendered r = render_scene(scene, projection, 0.0);
    const Expected want = expected_tint(r.view, hand_frame(90), {field});
    expect_colours(r, {{hand_frame(90), field}}, scene.beams[0], "across the axis");
    expect_same_pixels(tinted_pixels(scene, projection, 0.0), want,
                       std::string("across the axis, ") + (projection == Projection::parallel ? "parallel" : "perspective"));
  }
}

// Front-to-back accumulation of (rgb, alpha) terms, by hand.
struct Sum {
  glm::dvec3 c{0.0};
  double a = 0.0;
  void add(const glm::dvec3& rgb, double alpha) {
    c += (1.0 - a) * alpha * rgb;
    a += (1.0 - a) * alpha;
  }
};

void expect_pixel(const glm::vec4& got, const Sum& want, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want.c[i], 2e-5) << what << " channel " << i;
  EXPECT_NEAR(got.a, want.a, 2e-5) << what;
}

TEST(BeamHighlight, ColourOfARayInsideTheBeamAllTheWay) {
  // The centre ray of the along-axis view runs 64 mm through tissue, all of it inside the beam.
  Beam b = beam(0, -20, 20, -20, 20);
  b.color = glm::vec3(0.2f, 0.9f, 0.1f);
  b.tint_strength = 0.4f;
  const glm::dvec3 tinted = glm::dvec3(1.0) + 0.4 * (glm::dvec3(0.2, 0.9, 0.1) - glm::dvec3(1.0));
  const double volume_alpha = testing::path_opacity(kOpacity, kCube);
  {
    const Rendered r = render_scene(with_beams({b}), Projection::parallel, 0.0);
    Sum want;
    want.add(tinted, volume_alpha);
    expect_pixel(r.image.at(kPixels / 2, kPixels / 2), want, "surface off");
  }
  // With its surface drawn: the cap it enters through, the tinted tissue, the cap it leaves by.
  // The caps are the planes through the cube's nearest and farthest corners, the cube's faces.
  b.show_surface = true;
  b.surface_opacity = 0.3f;
  {
    const Rendered r = render_scene(with_beams({b}), Projection::parallel, 0.0);
    Sum want;
    want.add(glm::dvec3(0.2, 0.9, 0.1), 0.3);
    want.add(tinted, volume_alpha);
    want.add(glm::dvec3(0.2, 0.9, 0.1), 0.3);
    expect_pixel(r.image.at(kPixels / 2, kPixels / 2), want, "surface on");
  }
  // Highlighting off: the tissue's own colour between the caps.
  b.highlight = false;
  {
    const Rendered r = render_scene(with_beams({b}), Projection::parallel, 0.0);
    Sum want;
    want.add(glm::dvec3(0.2, 0.9, 0.1), 0.3);
    want.add(glm::dvec3(1.0), volume_alpha);
    want.add(glm::dvec3(0.2, 0.9, 0.1), 0.3);
    expect_pixel(r.image.at(kPixels / 2, kPixels / 2), want, "highlight off");
  }
}

TEST(BeamHighlight, SplitSampleAtTheBeamBoundaryHasTheCorrectedOpacity) {
  // A gantry-90 beam seen from anterior: the centre ray (+y) crosses the beam's side walls at
  // y = x1 and y = x2 scaled to depth SAD (the isocentre plane, x = 0), inside samples of any
  // step. Tissue before, inside and after the beam composites as three homogeneous paths.
  const double y_in = -7.3, y_out = 11.6;
  Beam b = beam(90, y_in, y_out, -20, 20);
  b.color = glm::vec3(0.f, 0.f, 1.f);
  b.tint_strength = 0.6f;
  const glm::dvec3 tinted = glm::dvec3(1.0) + 0.6 * (glm::dvec3(0, 0, 1) - glm::dvec3(1.0));
  for (double step : {1.0, 0.7, 2.3}) {
    Scene scene = with_beams({b});
    Camera cam;
    cam.width = cam.height = kPixels + 1;  // odd: the centre pixel's ray runs along x = z = 0
    RenderSettings s;
    s.step_mm = step;
    s.ert_threshold = 1.0;
    s.intersect = IntersectTest::watertight;
    Image image;
    ASSERT_TRUE(render(scene, cam, s, image).ok());
    Sum want;
    want.add(glm::dvec3(1.0), testing::path_opacity(kOpacity, y_in + 32.0));
    want.add(tinted, testing::path_opacity(kOpacity, y_out - y_in));
    want.add(glm::dvec3(1.0), testing::path_opacity(kOpacity, 32.0 - y_out));
    expect_pixel(image.at(kPixels / 2, kPixels / 2), want, "step " + std::to_string(step));
  }
}

TEST(BeamHighlight, OverlappingBeamsMixTheirTints) {
  // Two gantry-0 beams side by side overlapping in x in [-4, 6]; the ray at x = 1 is in both,
  // x = -10 in the first only, x = 12 in the second only.
  Beam red = beam(0, -20, 6, -20, 20);
  red.color = glm::vec3(1, 0, 0);
  red.tint_strength = 0.5f;
  Beam blue = beam(0, -4, 20, -20, 20);
  blue.color = glm::vec3(0, 0, 1);
  blue.tint_strength = 0.25f;
  const Scene scene = with_beams({red, blue});
  const Rendered r = render_scene(scene, Projection::parallel, 0.0);
  const double volume_alpha = testing::path_opacity(kOpacity, kCube);
  auto pixel_at = [&](double x_mm) {
    // The column whose ray runs closest to x.
    int best = 0;
    for (int x = 1; x < kPixels; ++x)
      if (std::abs(r.view.pixel_ray(x, kPixels / 2).origin.x - x_mm) <
          std::abs(r.view.pixel_ray(best, kPixels / 2).origin.x - x_mm))
        best = x;
    return r.image.at(best, kPixels / 2);
  };
  auto tinted_by = [](const glm::dvec3& rgb, double s) { return glm::dvec3(1.0) + s * (rgb - glm::dvec3(1.0)); };
  Sum both, first, second;
  // Strength 1 - (1 - 0.5)(1 - 0.25) = 0.625, colour the strength-weighted mean (2/3 red, 1/3 blue).
  both.add(tinted_by(glm::dvec3(2.0 / 3.0, 0.0, 1.0 / 3.0), 0.625), volume_alpha);
  first.add(tinted_by(glm::dvec3(1, 0, 0), 0.5), volume_alpha);
  second.add(tinted_by(glm::dvec3(0, 0, 1), 0.25), volume_alpha);
  expect_pixel(pixel_at(1.0), both, "both");
  expect_pixel(pixel_at(-10.0), first, "red only");
  expect_pixel(pixel_at(12.0), second, "blue only");
  // The same mix whichever beam comes first.
  const Rendered swapped = render_scene(with_beams({blue, red}), Projection::parallel, 0.0);
  for (std::size_t i = 0; i < r.image.pixels.size(); ++i)
    for (int c = 0; c < 4; ++c) ASSERT_NEAR(r.image.pixels[i][c], swapped.image.pixels[i][c], 1e-6);
}

// An MLC beam at gantry 0: 12 pairs of 5 mm between -30 and 30 mm across Y_b, some closed, some
// stepping, inside jaws that clip the outer ones.
Beam mlc_beam(std::vector<Rect>& open) {
  Beam b = beam(0, -24.7, 26.3, -27.2, 28.9);
  MlcGeometry mlc;
  for (int i = 0; i <= 12; ++i) mlc.boundaries_mm.push_back(-30.0 + 5.0 * i);
  b.mlc = mlc;
  const double bank1[12] = {-10, -12.2, -15.1, -6.6, 0, 0, -20.3, -18.8, -3.1, -9.9, -30, 2.2};
  const double bank2[12] = {5, 8.7, 14.6, 19.4, 0, 0, 3.4, 22.9, 16.2, 11.1, 30, 9.6};
  BeamControlPoint& cp = b.control_points[0];
  cp.leaves_mm.assign(bank1, bank1 + 12);
  cp.leaves_mm.insert(cp.leaves_mm.end(), bank2, bank2 + 12);
  // The open aperture by hand: each pair's opening clipped to the jaws; pairs 5 and 6 closed.
  for (int i = 0; i < 12; ++i) {
    const Rect r{std::max(bank1[i], cp.x1_mm), std::min(bank2[i], cp.x2_mm),
                 std::max(mlc.boundaries_mm[i], cp.y1_mm), std::min(mlc.boundaries_mm[i + 1], cp.y2_mm)};
    if (r.x1 > r.x0 && r.y1 > r.y0) open.push_back(r);
  }
  return b;
}

TEST(BeamHighlight, MlcOutlineTintsExactlyTheOpenAperture) {
  std::vector<Rect> open;
  const Beam b = mlc_beam(open);
  double area = 0.0;
  for (const Rect& r : open) area += (r.x1 - r.x0) * (r.y1 - r.y0);
  EXPECT_NEAR(area, open_field_area_mm2(b, b.control_points[0]), 1e-9);
  const Scene scene = with_beams({b});
  const Rendered r = render_scene(scene, Projection::parallel, 0.0);
  const Expected want = expected_tint(r.view, hand_frame(0), open);
  std::vector<Piece> pieces;
  for (const Rect& q : open) pieces.push_back({hand_frame(0), q});
  expect_colours(r, pieces, scene.beams[0], "MLC along the axis");
  for (IntersectTest test : {IntersectTest::watertight, IntersectTest::badouel})
    expect_same_pixels(tinted_pixels(scene, Projection::parallel, 0.0, test), want,
                       std::string("MLC along the axis, ") + to_string(test));
  // The tinted area is the aperture's, magnified to the cube's exit, within a pixel along its
  // outline.
  const double pixel_mm = glm::length(r.view.pixel_ray(1, 0).origin - r.view.pixel_ray(0, 0).origin);
  const double m = (kSad + 32.0) / kSad;
  double outline_mm = 0.0;
  for (const Rect& q : open) outline_mm += 2.0 * ((q.x1 - q.x0) + (q.y1 - q.y0)) * m;
  EXPECT_NEAR(want.count * pixel_mm * pixel_mm, area * m * m, 0.5 * outline_mm * pixel_mm);
  // Across the axis, the same MLC beam from the side.
  const Rendered side = render_scene(scene, Projection::parallel, 90.0);
  const Expected want_side = expected_tint(side.view, hand_frame(0), open);
  expect_colours(side, pieces, scene.beams[0], "MLC across the axis");
  expect_same_pixels(tinted_pixels(scene, Projection::parallel, 90.0), want_side, "MLC across the axis");
}

TEST(BeamHighlight, ArcTintsTheUnionOfItsControlPoints) {
  // Three control points of a gantry arc (-20, 0, 20 degrees) with overlapping fields: inside
  // wherever any field is (a parity over all pieces would clear the overlaps).
  Beam arc = beam(0, -6, 6, -6, 6);
  arc.type = "DYNAMIC";
  arc.arc = true;
  for (double g : {-20.0, 20.0}) {
    BeamControlPoint cp = arc.control_points[0];
    cp.gantry_deg = g;
    arc.control_points.push_back(cp);
  }
  const Scene scene = with_beams({arc});
  const std::vector<bool> got = tinted_pixels(scene, Projection::parallel, 0.0);
  // Expected: the union of the control points' fields, each by its own frame (by hand below).
  const Rendered r = render_scene(scene, Projection::parallel, 0.0);
  std::vector<Piece> pieces;
  for (double g_deg : {0.0, -20.0, 20.0}) {
    const double g = g_deg * 3.14159265358979323846 / 180.0;
    // Gantry g about the IEC Y_f (the head, +z for HFS): the source moves toward the patient's
    // left (+x) for positive g.
    pieces.push_back({{{kSad * std::sin(g), -kSad * std::cos(g), 0.0},
                       {-std::sin(g), std::cos(g), 0.0},
                       {std::cos(g), std::sin(g), 0.0},
                       {0, 0, 1}},
                      {-6, 6, -6, 6}});
  }
  Expected want;
  want.tinted.resize(got.size());
  for (int y = 0; y < kPixels; ++y)
    for (int x = 0; x < kPixels; ++x) {
      const Ray ray = r.view.pixel_ray(x, y);
      double len = 0.0;
      for (const Piece& p : pieces) len = std::max(len, length_inside(ray, p.frame, p.field));
      want.add(std::size_t(y) * kPixels + std::size_t(x), len);
    }
  expect_same_pixels(got, want, "arc");
  // The colours say how much of each ray is inside: the union, where a parity over all pieces
  // would clear the overlaps.
  expect_colours(r, pieces, arc, "arc");
}

TEST(BeamHighlight, SurfaceMethodsAndCompositingPathsAgreeWithBeams) {
  // A jaw beam and an MLC beam with surfaces and highlighting, in the demo head: brute, rects and
  // grid bitwise identical in both projections, and the fast compositing bitwise the reference
  // path (flat and shaded).
  Scene scene = make_demo_scene();
  std::vector<Rect> open;
  Beam a = beam(30, -20, 25, -15, 30);
  a.show_surface = true;
  Beam m = mlc_beam(open);
  m.control_points[0].gantry_deg = 270;
  m.show_surface = true;
  m.color = glm::vec3(1.f, 0.8f, 0.f);
  scene.beams = {a, m};
  update_beam_surfaces(scene);
  for (Projection projection : {Projection::parallel, Projection::perspective})
    for (IntersectTest test : {IntersectTest::badouel, IntersectTest::watertight}) {
      const std::string what = std::string(projection == Projection::parallel ? "parallel " : "perspective ") +
                               to_string(test);
      const Rendered brute = render_scene(scene, projection, 25.0, SurfaceMethod::brute, test);
      const Rendered rects = render_scene(scene, projection, 25.0, SurfaceMethod::rects, test);
      const Rendered grid = render_scene(scene, projection, 25.0, SurfaceMethod::grid, test);
      EXPECT_TRUE(bitwise_equal(brute.image, rects.image)) << what;
      EXPECT_TRUE(bitwise_equal(brute.image, grid.image)) << what;
      for (bool shading : {false, true}) {
        const Rendered fast = render_scene(scene, projection, 25.0, SurfaceMethod::grid, test, false, shading);
        const Rendered ref = render_scene(scene, projection, 25.0, SurfaceMethod::grid, test, true, shading);
        EXPECT_TRUE(bitwise_equal(fast.image, ref.image)) << what << " shading " << shading;
      }
    }
  // The beams do change the picture (highlighting is not a no-op here).
  Scene plain = scene;
  for (Beam& b : plain.beams) b.highlight = false;
  EXPECT_FALSE(bitwise_equal(render_scene(scene, Projection::parallel, 25.0).image,
                             render_scene(plain, Projection::parallel, 25.0).image));
}

TEST(BeamHighlight, BeamsDoNotMoveTheView) {
  // A wide lateral beam reaches far past the cube; the camera still frames the cube alone.
  const Scene cube = cube_scene();
  const Scene with_beam = with_beams({beam(90, -150, 150, -150, 150)});
  ASSERT_FALSE(with_beam.meshes.empty());
  const BoundingSphere a = cube.bounds(), b = with_beam.bounds();
  EXPECT_EQ(a.center, b.center);
  EXPECT_EQ(a.radius_mm, b.radius_mm);
  EXPECT_DOUBLE_EQ(b.radius_mm, 0.5 * std::sqrt(3.0) * kCube);
  // Beams alone are framed by their own surfaces.
  Scene beams_only = with_beam;
  beams_only.volume.reset();
  EXPECT_GT(beams_only.bounds().radius_mm, b.radius_mm);
}

TEST(BeamHighlight, StatsCountTheHighlightedBeams) {
  Beam a = beam(0, -10, 10, -10, 10), b = beam(90, -10, 10, -10, 10), c = beam(180, -10, 10, -10, 10);
  b.highlight = false;
  c.tint_strength = 0.f;
  c.show_surface = true;
  const Scene scene = with_beams({a, b, c});
  Camera cam;
  cam.width = cam.height = 16;
  Image image;
  auto st = render(scene, cam, {}, image);
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->beams, 3u);
  EXPECT_EQ(st->beams_highlighted, 1u);
  EXPECT_EQ(st->beam_faces, 24u);  // b has neither surface nor highlighting: no mesh
}

}  // namespace
}  // namespace rvx
