// Beam geometry against values worked out by hand from IEC 61217 (see docs/radiotherapy.md):
// directions per patient position, the closed form of the HFS central axis, jaws, collimator and
// couch rotation, and the beam surface as a solid (watertight, outward, the right volume, the
// same inside as an analytic point-in-field test).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>

#include "scene/beam.h"
#include "scene/scene.h"

namespace rvx {
namespace {

constexpr double kPi = std::numbers::pi;
// Patient directions in LPS.
const glm::dvec3 kToLeft{1, 0, 0}, kToRight{-1, 0, 0}, kToPosterior{0, 1, 0}, kToAnterior{0, -1, 0};

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tol, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

Beam jaw_beam(double gantry, double collimator = 0, double couch = 0, PatientPosition pos = PatientPosition::hfs) {
  Beam b;
  b.name = "test";
  b.patient_position = pos;
  BeamControlPoint cp;
  cp.gantry_deg = gantry;
  cp.collimator_deg = collimator;
  cp.couch_deg = couch;
  cp.isocenter_mm = {10.0, -20.0, 30.0};
  cp.x1_mm = -30;
  cp.x2_mm = 50;
  cp.y1_mm = -20;
  cp.y2_mm = 40;
  b.control_points.push_back(cp);
  return b;
}

TEST(PatientPosition, CodesRoundTripAndUnknownOnesAreRefused) {
  for (const char* code : {"HFS", "HFP", "FFS", "FFP", "HFDR", "HFDL", "FFDR", "FFDL"}) {
    const auto p = parse_patient_position(code);
    ASSERT_TRUE(p) << code;
    EXPECT_STREQ(to_string(*p), code);
    const glm::dmat3 m = table_top_to_patient(*p);
    EXPECT_NEAR(glm::determinant(m), 1.0, 1e-12) << code;  // a rotation, no mirror
  }
  EXPECT_EQ(parse_patient_position("HFS "), PatientPosition::hfs);  // DICOM pads CS values
  EXPECT_FALSE(parse_patient_position("SITTING"));
  EXPECT_FALSE(parse_patient_position("LFP"));
  EXPECT_FALSE(parse_patient_position(""));
}

// Worked out by picturing each set-up (observer at the foot of the couch facing the gantry;
// gantry 0 source above, 90 on the observer's right, 180 below, 270 on the left):
//   HFS  supine, head to gantry: up = anterior, right of observer = patient left
//   HFP  prone, head to gantry:  up = posterior, right = patient right
//   FFS  supine, feet to gantry: up = anterior, right = patient right
//   FFP  prone, feet to gantry:  up = posterior, right = patient left
//   HFDL on the left side, head to gantry: up = patient right, right = anterior
//   HFDR on the right side, head to gantry: up = patient left, right = posterior
//   FFDL on the left side, feet to gantry: up = patient right, right = posterior
//   FFDR on the right side, feet to gantry: up = patient left, right = anterior
// A beam from a side travels toward the opposite side.
TEST(BeamGeometry, DirectionAtCardinalGantryAnglesForEveryPatientPosition) {
  struct Case {
    PatientPosition pos;
    glm::dvec3 travel[4];  // gantry 0, 90, 180, 270
  };
  const Case cases[] = {
      {PatientPosition::hfs, {kToPosterior, kToRight, kToAnterior, kToLeft}},
      {PatientPosition::hfp, {kToAnterior, kToLeft, kToPosterior, kToRight}},
      {PatientPosition::ffs, {kToPosterior, kToLeft, kToAnterior, kToRight}},
      {PatientPosition::ffp, {kToAnterior, kToRight, kToPosterior, kToLeft}},
      {PatientPosition::hfdl, {kToLeft, kToPosterior, kToRight, kToAnterior}},
      {PatientPosition::hfdr, {kToRight, kToAnterior, kToLeft, kToPosterior}},
      {PatientPosition::ffdl, {kToLeft, kToAnterior, kToRight, kToPosterior}},
      {PatientPosition::ffdr, {kToRight, kToPosterior, kToLeft, kToAnterior}},
  };
  for (const Case& c : cases)
    for (int g = 0; g < 4; ++g) {
      const Beam beam = jaw_beam(90.0 * g, 0, 0, c.pos);
      const BeamFrame f = beam_frame(beam, beam.control_points[0]);
      const std::string what = std::string(to_string(c.pos)) + " gantry " + std::to_string(90 * g);
      expect_near(f.axis, c.travel[g], 1e-12, what);
      expect_near(f.source_mm, f.isocenter_mm - 1000.0 * c.travel[g], 1e-9, what);
    }
}

// HFS closed form: in the fixed system the beam travels (−sin g, 0, −cos g); the couch turns the
// patient by t, so in table-top coordinates it is Rz(−t) of that; for HFS, LPS = (X_t, −Z_t, Y_t).
glm::dvec3 hfs_axis(double g_deg, double t_deg) {
  const double g = g_deg * kPi / 180, t = t_deg * kPi / 180;
  const double xt = -std::sin(g) * std::cos(t), yt = std::sin(g) * std::sin(t), zt = -std::cos(g);
  return {xt, -zt, yt};
}

TEST(BeamGeometry, CentralAxisThroughTheIsocentreForManyAngleTriples) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, 360.0);
  for (int n = 0; n < 500; ++n) {
    const double g = angle(rng), c = angle(rng), t = angle(rng);
    const Beam beam = jaw_beam(g, c, t);
    const BeamFrame f = beam_frame(beam, beam.control_points[0]);
    expect_near(f.axis, hfs_axis(g, t), 1e-12, "axis");
    // The source lies on the axis through the isocentre, SAD away; the collimator does not
    // move it.
    expect_near(f.source_mm + 1000.0 * f.axis, f.isocenter_mm, 1e-9, "source");
    EXPECT_NEAR(glm::length(f.source_mm - f.isocenter_mm), 1000.0, 1e-9);
    const Beam no_coll = jaw_beam(g, 0.0, t);
    expect_near(beam_frame(no_coll, no_coll.control_points[0]).source_mm, f.source_mm, 1e-9, "collimator");
    // The rotation is proper and orthonormal.
    const glm::dmat3 r = f.rotation;
    const glm::dmat3 rtr = glm::transpose(r) * r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(rtr[i][j], i == j ? 1.0 : 0.0, 1e-12);
    EXPECT_NEAR(glm::determinant(r), 1.0, 1e-12);
  }
}

TEST(BeamGeometry, FieldEdgesAtTheIsocentrePlaneAreTheJaws) {
  // HFS gantry 0, collimator 0: X_b is the patient's left (+x), Y_b the head (+z); the
  // isocentre plane is the coronal plane through the isocentre.
  const Beam beam = jaw_beam(0);
  const BeamFrame f = beam_frame(beam, beam.control_points[0]);
  expect_near(f.at_isocenter_plane(-30, -20), f.isocenter_mm + glm::dvec3(-30, 0, -20), 1e-12, "X1,Y1");
  expect_near(f.at_isocenter_plane(50, 40), f.isocenter_mm + glm::dvec3(50, 0, 40), 1e-12, "X2,Y2");

  // Every surface vertex lies on a ray from the source through a jaw corner, and each corner
  // has its ray, at any angles.
  for (const auto& [g, c, t] : {std::tuple{0.0, 0.0, 0.0}, {33.0, 70.0, 10.0}, {250.0, 315.0, 275.0}}) {
    const Beam b = jaw_beam(g, c, t);
    const BeamFrame fr = beam_frame(b, b.control_points[0]);
    const TriangleMesh m = beam_surface(b, 0, fr.isocenter_mm - 200.0, fr.isocenter_mm + 200.0);
    ASSERT_EQ(m.vertices.size(), 8u);
    ASSERT_EQ(m.triangles.size(), 12u);
    std::set<int> corners_used;
    for (const glm::vec3& v : m.vertices) {
      const glm::dvec3 d = glm::normalize(glm::dvec3(v) - fr.source_mm);
      int found = -1;
      for (int k = 0; k < 4; ++k) {
        const glm::dvec3 corner = fr.at_isocenter_plane(k & 1 ? 50 : -30, k & 2 ? 40 : -20);
        if (glm::length(d - glm::normalize(corner - fr.source_mm)) < 1e-6) found = k;
      }
      EXPECT_GE(found, 0) << "vertex off every corner ray";
      corners_used.insert(found);
    }
    EXPECT_EQ(corners_used.size(), 4u);
  }
}

TEST(BeamGeometry, CollimatorRotationTurnsTheFieldAboutTheAxis) {
  // HFS gantry 0: Z_b points to the source (anterior). Collimator 90, right-handed about Z_b,
  // takes X_b (left, +x) to +Y_g (the gantry side, the head, +z) and Y_b (+z) to −X (right, −x).
  const Beam b90 = jaw_beam(0, 90);
  const BeamFrame f = beam_frame(b90, b90.control_points[0]);
  expect_near(f.at_isocenter_plane(50, 40), f.isocenter_mm + glm::dvec3(-40, 0, 50), 1e-12, "coll 90");
  const Beam b270 = jaw_beam(0, 270);
  expect_near(beam_frame(b270, b270.control_points[0]).at_isocenter_plane(50, 40),
              f.isocenter_mm + glm::dvec3(40, 0, -50), 1e-12, "coll 270");
  // Any collimator angle: the field corner turns by that angle about the axis, in the plane.
  for (double c = 0; c < 360; c += 15) {
    const Beam b = jaw_beam(0, c);
    const glm::dvec3 p = beam_frame(b, b.control_points[0]).at_isocenter_plane(50, 0) - f.isocenter_mm;
    const double a = c * kPi / 180;
    expect_near(p, glm::dvec3(50 * std::cos(a), 0, 50 * std::sin(a)), 1e-9, "coll " + std::to_string(c));
  }
}

TEST(BeamGeometry, CouchRotationIsAboutTheVerticalThroughTheIsocentre) {
  // HFS: the room's vertical is the patient's anterior (−y). Gantry 90 (source on the room's
  // right), couch t: the source circles the isocentre in the horizontal plane (the patient's
  // coronal plane) at SAD: iso + SAD (cos t, 0, −sin t). Couch 90 turns the head end to the
  // observer's left, so the beam comes from the feet.
  for (double t = 0; t < 360; t += 10) {
    const Beam b = jaw_beam(90, 0, t);
    const BeamFrame f = beam_frame(b, b.control_points[0]);
    const double a = t * kPi / 180;
    expect_near(f.source_mm, f.isocenter_mm + 1000.0 * glm::dvec3(std::cos(a), 0, -std::sin(a)), 1e-9,
                "couch " + std::to_string(t));
  }
  const Beam feet = jaw_beam(90, 0, 90);
  expect_near(beam_frame(feet, feet.control_points[0]).axis, glm::dvec3(0, 0, 1), 1e-12, "travels to the head");
  // Gantry 0: the couch turns the field about the vertical axis, the source stays above.
  for (double t = 0; t < 360; t += 30) {
    const Beam b = jaw_beam(0, 0, t);
    const BeamFrame f = beam_frame(b, b.control_points[0]);
    expect_near(f.source_mm, f.isocenter_mm + glm::dvec3(0, -1000, 0), 1e-9, "gantry 0 source");
    const double a = t * kPi / 180;
    // X_b (patient left at couch 0) turns by −t in the patient: Rz(−t) (1, 0, 0)_t.
    expect_near(f.rotation * glm::dvec3(1, 0, 0), glm::dvec3(std::cos(a), 0, -std::sin(a)), 1e-12, "X_b");
  }
}

TEST(BeamGeometry, TableTopPitchAndRollAreRightHandedAboutTheTableAxes) {
  // Pitch p about X_t: a gantry-0 beam (travelling −Z_f) in table coordinates is
  // Rx(−p)(0,0,−1) = (0, −sin p, −cos p).
  Beam b = jaw_beam(0);
  b.control_points[0].table_top_pitch_deg = 10;
  const double p = 10 * kPi / 180;
  // LPS = (X_t, −Z_t, Y_t).
  expect_near(beam_frame(b, b.control_points[0]).axis, glm::dvec3(0, std::cos(p), -std::sin(p)), 1e-12, "pitch");
  b.control_points[0].table_top_pitch_deg = 0;
  b.control_points[0].table_top_roll_deg = 10;
  // Roll r about Y_t: Ry(−r)(0,0,−1) = (sin r, 0, −cos r).
  expect_near(beam_frame(b, b.control_points[0]).axis, glm::dvec3(std::sin(p), std::cos(p), 0), 1e-12, "roll");
}

// Signed volume (divergence theorem): positive when the normals point outward.
double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += glm::dot(glm::dvec3(m.vertices[t.x]), glm::cross(glm::dvec3(m.vertices[t.y]), glm::dvec3(m.vertices[t.z])));
  return v / 6.0;
}

// Distinct undirected edges.
std::size_t edge_count(const TriangleMesh& m) {
  std::set<std::pair<unsigned, unsigned>> edges;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e) edges.insert({std::min(t[e], t[(e + 1) % 3]), std::max(t[e], t[(e + 1) % 3])});
  return edges.size();
}

Beam mlc_beam(std::vector<double> bank1, std::vector<double> bank2, MlcGeometry::Axis axis = MlcGeometry::Axis::x) {
  Beam b = jaw_beam(20, 10, 350);
  MlcGeometry mlc;
  mlc.axis = axis;
  const std::size_t n = bank1.size();
  for (std::size_t i = 0; i <= n; ++i) mlc.boundaries_mm.push_back(-5.0 * double(n) + 10.0 * double(i));
  b.mlc = mlc;
  auto& cp = b.control_points[0];
  cp.x1_mm = cp.y1_mm = -100;
  cp.x2_mm = cp.y2_mm = 100;
  cp.leaves_mm = bank1;
  cp.leaves_mm.insert(cp.leaves_mm.end(), bank2.begin(), bank2.end());
  return b;
}

// Depths of the box corners from the source along the axis: the span the surface is cut to.
std::pair<double, double> box_depths(const BeamFrame& f, const glm::dvec3& lo, const glm::dvec3& hi) {
  double a = 1e300, b = -1e300;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 c((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
    a = std::min(a, glm::dot(c - f.source_mm, f.axis));
    b = std::max(b, glm::dot(c - f.source_mm, f.axis));
  }
  return {a, b};
}

// Inside the divergent field between the two depths, by projecting the point onto the
// isocentre plane: the analytic answer the mesh must reproduce.
bool inside_field(const Beam& beam, const glm::dvec3& p, double d_near, double d_far) {
  const BeamControlPoint& cp = beam.control_points[0];
  const BeamFrame f = beam_frame(beam, cp);
  const glm::dvec3 q = glm::transpose(f.rotation) * (p - f.isocenter_mm);
  const double depth = beam.sad_mm - q.z;
  if (depth < d_near || depth > d_far) return false;
  const double x = q.x * beam.sad_mm / depth, y = q.y * beam.sad_mm / depth;
  for (const FieldRect& r : open_field(beam, cp))
    if (x > r.x0 && x < r.x1 && y > r.y0 && y < r.y1) return true;
  return false;
}

// Crossings of the ray p + s d (s > 0) with the mesh, double-precision Möller–Trumbore.
int crossings(const TriangleMesh& m, const glm::dvec3& p, const glm::dvec3& d) {
  int n = 0;
  for (const auto& t : m.triangles) {
    const glm::dvec3 a(m.vertices[t.x]), b(m.vertices[t.y]), c(m.vertices[t.z]);
    const glm::dvec3 e1 = b - a, e2 = c - a, h = glm::cross(d, e2);
    const double det = glm::dot(e1, h);
    if (std::abs(det) < 1e-14) continue;
    const glm::dvec3 s = p - a;
    const double u = glm::dot(s, h) / det;
    if (u < 0 || u > 1) continue;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) / det;
    if (v < 0 || u + v > 1) continue;
    if (glm::dot(e2, q) / det > 0) ++n;
  }
  return n;
}

void expect_solid_of_the_field(const Beam& beam, int pieces, const std::string& what) {
  const BeamFrame f = beam_frame(beam, beam.control_points[0]);
  const glm::dvec3 lo = f.isocenter_mm - glm::dvec3(120, 90, 150), hi = f.isocenter_mm + glm::dvec3(110, 100, 80);
  const TriangleMesh m = beam_surface(beam, 3, lo, hi);
  EXPECT_EQ(m.beam, 3);
  EXPECT_EQ(open_edge_count(m), 0u) << what;
  // Euler: each closed piece is a sphere, V - E + F = 2.
  EXPECT_EQ(long(m.vertices.size()) - long(edge_count(m)) + long(m.triangles.size()), 2L * pieces) << what;
  const auto [d_near, d_far] = box_depths(f, lo, hi);
  const double s = beam.sad_mm;
  const double area = open_field_area_mm2(beam, beam.control_points[0]);
  // Frustum of a pyramid with apex at the source: area (d^3) / (3 SAD^2) between the depths.
  const double volume = area * (d_far * d_far * d_far - d_near * d_near * d_near) / (3 * s * s);
  EXPECT_NEAR(signed_volume(m), volume, 1e-4 * volume) << what;
  for (const glm::vec3& v : m.vertices) {
    const double d = glm::dot(glm::dvec3(v) - f.source_mm, f.axis);
    EXPECT_GE(d, d_near - 1e-3) << what;
    EXPECT_LE(d, d_far + 1e-3) << what;
  }
  // The same inside as the analytic test for random points (rays in random directions).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int inside = 0;
  for (int n = 0; n < 400; ++n) {
    glm::dvec3 p = lo + (hi - lo) * glm::dvec3(u(rng), u(rng), u(rng));
    // Half the points near the central axis, where the openings are.
    if (n % 2) p = f.isocenter_mm + f.rotation * glm::dvec3(120 * u(rng) - 60, 120 * u(rng) - 60, 300 * u(rng) - 150);
    const glm::dvec3 d = glm::normalize(glm::dvec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
    const bool expected = inside_field(beam, p, d_near, d_far);
    inside += expected;
    EXPECT_EQ(crossings(m, p, d) % 2 == 1, expected) << what << " point " << n;
  }
  EXPECT_GT(inside, 0) << what;
}

TEST(BeamSurface, JawFieldIsAClosedOutwardFrustumCutToTheBox) {
  expect_solid_of_the_field(jaw_beam(0), 1, "jaws g0");
  expect_solid_of_the_field(jaw_beam(123, 45, 300), 1, "jaws oblique");
  expect_solid_of_the_field(jaw_beam(270, 0, 0, PatientPosition::ffdl), 1, "jaws FFDL");
}

TEST(BeamSurface, MlcOutlineOfAdjacentOpenLeafPairs) {
  // A staircase of overlapping openings: one outline.
  expect_solid_of_the_field(mlc_beam({-20, -10, -30, -5, 0}, {10, 25, 5, 30, 15}), 1, "staircase");
  // Leaf pair 3 closed: two pieces; pair 5 open but not overlapping pair 4: three.
  expect_solid_of_the_field(mlc_beam({-20, -10, 0, -5, 10}, {10, 25, 0, 5, 30}), 3, "closed pair");
  // Openings that touch at a corner only stay separate closed pieces.
  expect_solid_of_the_field(mlc_beam({-20, 0}, {0, 20}), 2, "corner");
  // Identical neighbouring openings merge into one rectangle: the 12 faces of a jaw field.
  expect_solid_of_the_field(mlc_beam({-10, -10, -10}, {10, 10, 10}), 1, "rectangle");
  EXPECT_EQ(beam_surface(mlc_beam({-10, -10, -10}, {10, 10, 10}), 0, {-200, -200, -200}, {200, 200, 200}).triangles.size(),
            12u);
  // Leaves along Y (MLCY) mirror the (u, v) -> (x, y) map.
  expect_solid_of_the_field(mlc_beam({-20, -10, -30, -5}, {10, 25, 5, 30}, MlcGeometry::Axis::y), 1, "MLCY");
}

TEST(BeamSurface, MlcIsClippedByTheJaws) {
  Beam b = mlc_beam({-80, -10, -30, -5, 0}, {10, 25, 5, 30, 90});
  auto& cp = b.control_points[0];
  cp.x1_mm = -15;
  cp.x2_mm = 20;
  cp.y1_mm = -18;  // cuts into pair 1 (boundaries -25..-15) and closes nothing else
  cp.y2_mm = 12;   // pair 5 (15..25) lies behind the jaw
  // Hand-computed: pair 1 y -18..-15 (3 mm) x -15..10 (25); pair 2 y -15..-5 x -10..20 (30);
  // pair 3 y -5..5 x -15..5 (20); pair 4 y 5..12 (7) x -5..20 (25).
  EXPECT_DOUBLE_EQ(open_field_area_mm2(b, cp), 3 * 25 + 10 * 30 + 10 * 20 + 7 * 25);
  expect_solid_of_the_field(b, 1, "clipped");
  // Random leaf patterns: always a closed solid of the right volume.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-40, 40);
  for (int n = 0; n < 20; ++n) {
    std::vector<double> a(12), c(12);
    for (int i = 0; i < 12; ++i) {
      a[i] = pos(rng);
      c[i] = a[i] + std::max(0.0, pos(rng) + 10);
    }
    Beam r = mlc_beam(a, c);
    if (open_field_area_mm2(r, r.control_points[0]) == 0) continue;
    const TriangleMesh m = beam_surface(r, 0, {-300, -300, -300}, {300, 300, 300});
    EXPECT_EQ(open_edge_count(m), 0u);
    EXPECT_GT(signed_volume(m), 0);
  }
}

TEST(BeamSurface, ArcHasOneClosedPiecePerControlPoint) {
  Beam b = jaw_beam(0);
  b.type = "DYNAMIC";
  b.arc = true;
  b.control_points.clear();
  for (int k = 0; k <= 36; ++k) {
    BeamControlPoint cp = jaw_beam(0).control_points[0];
    cp.gantry_deg = 180.0 + 10.0 * k;  // 180 -> 180 through 0 going clockwise
    b.control_points.push_back(cp);
  }
  const TriangleMesh m = beam_surface(b, 0, {-200, -200, -200}, {200, 200, 200});
  EXPECT_EQ(m.triangles.size(), 37u * 12u);
  EXPECT_EQ(open_edge_count(m), 0u);
  b.arc = false;
  EXPECT_EQ(beam_surface(b, 0, {-200, -200, -200}, {200, 200, 200}).triangles.size(), 12u);
}

TEST(BeamSurface, NothingWhenTheBeamPointsAwayFromTheBox) {
  // Gantry 0 (travelling +y) with the box entirely above the source.
  const Beam b = jaw_beam(0);
  EXPECT_TRUE(beam_surface(b, 0, {-100, -3000, -100}, {100, -2000, 100}).triangles.empty());
}

TEST(BeamValidate, NamesTheFieldOfEachBadValue) {
  auto problem = [](auto edit) {
    Beam b = mlc_beam({-10, -10}, {10, 10});
    edit(b);
    return b.validate();
  };
  EXPECT_EQ(problem([](Beam&) {}), "");
  EXPECT_NE(problem([](Beam& b) { b.sad_mm = 0; }).find("SAD"), std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.sad_mm = -5; }).find("SAD"), std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.control_points[0].gantry_deg = std::nan(""); }).find("gantry angle"),
            std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.control_points[0].couch_deg = INFINITY; }).find("couch"), std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.control_points[0].collimator_deg = std::nan(""); }).find("collimator"),
            std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.control_points[0].isocenter_mm.y = std::nan(""); }).find("isocentre"),
            std::string::npos);
  EXPECT_NE(problem([](Beam& b) {
              b.control_points[0].x1_mm = 20;
              b.control_points[0].x2_mm = 10;
            }).find("X1 (20 mm) lies past X2"),
            std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.control_points[0].y2_mm = 1e6; }).find("jaw Y2"), std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.control_points[0].leaves_mm[3] = 5000; }).find("leaf 2 of bank 2"),
            std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.control_points[0].leaves_mm[0] = 15; }).find("leaf pair 1"), std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.control_points[0].leaves_mm.pop_back(); }).find("leaf positions"),
            std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.mlc->boundaries_mm[1] = -20; }).find("boundaries must increase"),
            std::string::npos);
  // Leaves open only behind the jaws: nothing is irradiated.
  EXPECT_NE(problem([](Beam& b) {
              b.control_points[0].x1_mm = 30;
              b.control_points[0].x2_mm = 60;
            }).find("closed"),
            std::string::npos);
  EXPECT_NE(problem([](Beam& b) {
              b.mlc.reset();
              b.control_points[0].leaves_mm.clear();
              b.control_points[0].x1_mm = -INFINITY;
            }).find("unbounded"),
            std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.tint_strength = 2; }).find("tint"), std::string::npos);
  EXPECT_NE(problem([](Beam& b) { b.control_points.clear(); }).find("control points"), std::string::npos);
}

TEST(SceneBeams, SurfacesAreCutToTheVolumeAndReplacedOnUpdate) {
  Scene scene;
  Volume v;
  v.geometry.dims = {100, 80, 60};
  v.geometry.spacing_mm = {2, 2, 3};
  v.geometry.origin_mm = {-99, -79, -88.5};
  v.voxels = std::vector<float>(v.geometry.voxel_count(), 0.f);
  scene.volume = v;
  scene.transfer_function = greyscale_ramp(100.0, 0.0);
  scene.beams.push_back(jaw_beam(0));
  scene.beams.push_back(jaw_beam(90));
  scene.beams[1].show_surface = false;
  scene.beams[1].highlight = false;  // nothing to draw for it
  scene.meshes.push_back(make_box({-10, -10, -10}, {10, 10, 10}));
  update_beam_surfaces(scene);
  ASSERT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.meshes[1].beam, 0);
  EXPECT_EQ(scene.validate(), "");
  // The box the beam is cut to: the volume's voxel-covered box.
  const SceneBox box = beam_bounds(scene);
  expect_near(box.lo, {-100, -80, -90}, 1e-9, "lo");
  expect_near(box.hi, {100, 80, 90}, 1e-9, "hi");
  scene.beams[1].highlight = true;
  update_beam_surfaces(scene);
  ASSERT_EQ(scene.meshes.size(), 3u);
  EXPECT_EQ(scene.meshes[2].beam, 1);
  EXPECT_EQ(scene.meshes[2].rgba.a, 0.f);  // surface off: crossings still decide the highlighting
  scene.beams[0].control_points[0].x1_mm = 60;
  EXPECT_NE(scene.validate().find("beam 0 'test'"), std::string::npos);
}

}  // namespace
}  // namespace rvx
