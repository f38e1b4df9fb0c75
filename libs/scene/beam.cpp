#include "scene/beam.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

namespace rvx {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Right-handed rotations about the positive axes (IEC 61217: clockwise seen from the origin
// looking along the axis).
glm::dmat3 rot_x(double deg) {
  const double c = std::cos(deg * kDegToRad), s = std::sin(deg * kDegToRad);
  return glm::dmat3(1, 0, 0, 0, c, s, 0, -s, c);  // columns
}
glm::dmat3 rot_y(double deg) {
  const double c = std::cos(deg * kDegToRad), s = std::sin(deg * kDegToRad);
  return glm::dmat3(c, 0, -s, 0, 1, 0, s, 0, c);
}
glm::dmat3 rot_z(double deg) {
  const double c = std::cos(deg * kDegToRad), s = std::sin(deg * kDegToRad);
  return glm::dmat3(c, s, 0, -s, c, 0, 0, 0, 1);
}

struct PositionAxes {
  PatientPosition position;
  const char* code;
  // Where the patient's left, head and anterior point, in table-top coordinates.
  glm::dvec3 left, head, anterior;
};

constexpr glm::dvec3 kX{1, 0, 0}, kY{0, 1, 0}, kZ{0, 0, 1};
const PositionAxes kPositions[] = {
    {PatientPosition::hfs, "HFS", kX, kY, kZ},
    {PatientPosition::hfp, "HFP", -kX, kY, -kZ},
    {PatientPosition::ffs, "FFS", -kX, -kY, kZ},
    {PatientPosition::ffp, "FFP", kX, -kY, -kZ},
    // Decubitus: lying on the named side, so that side points down (−Z_t).
    {PatientPosition::hfdr, "HFDR", kZ, kY, -kX},
    {PatientPosition::hfdl, "HFDL", -kZ, kY, kX},
    {PatientPosition::ffdr, "FFDR", kZ, -kY, kX},
    {PatientPosition::ffdl, "FFDL", -kZ, -kY, -kX},
};

const PositionAxes& axes_of(PatientPosition p) {
  for (const auto& a : kPositions)
    if (a.position == p) return a;
  return kPositions[0];
}

bool finite(double v) { return std::isfinite(v); }

// One open leaf pair (or the jaw rectangle) in (u, v): u along leaf travel, v across.
struct Row {
  std::size_t pair;
  double u0, u1, v0, v1;
  std::size_t last_pair;  // after merging neighbours with the same opening
};

bool mlc_along_x(const Beam& beam) { return !beam.mlc || beam.mlc->axis == MlcGeometry::Axis::x; }

std::vector<Row> open_rows(const Beam& beam, const BeamControlPoint& cp) {
  std::vector<Row> rows;
  const bool along_x = mlc_along_x(beam);
  const double u_lo = along_x ? cp.x1_mm : cp.y1_mm, u_hi = along_x ? cp.x2_mm : cp.y2_mm;
  const double v_lo = along_x ? cp.y1_mm : cp.x1_mm, v_hi = along_x ? cp.y2_mm : cp.x2_mm;
  if (!beam.mlc || cp.leaves_mm.empty()) {
    if (u_hi > u_lo && v_hi > v_lo && finite(u_hi - u_lo) && finite(v_hi - v_lo))
      rows.push_back({0, u_lo, u_hi, v_lo, v_hi, 0});
    return rows;
  }
  const auto& b = beam.mlc->boundaries_mm;
  const std::size_t n = beam.mlc->pairs();
  if (cp.leaves_mm.size() != 2 * n) return rows;
  for (std::size_t i = 0; i < n; ++i) {
    const double v0 = std::max(b[i], v_lo), v1 = std::min(b[i + 1], v_hi);
    const double u0 = std::max(cp.leaves_mm[i], u_lo), u1 = std::min(cp.leaves_mm[n + i], u_hi);
    if (v1 > v0 && u1 > u0) rows.push_back({i, u0, u1, v0, v1, i});
  }
  return rows;
}

// Triangulated cap of the rows of one control point: 2D points in BLD (x, y) and triangles
// counter-clockwise seen from the source (+Z_b). Adjacent rows whose openings overlap share
// their common edge, so the cap has no T-junction; rows that do not overlap start a new piece
// with its own points (two openings touching at a corner stay two closed surfaces).
struct Cap {
  std::vector<glm::dvec2> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

std::vector<Cap> field_caps(const Beam& beam, const BeamControlPoint& cp) {
  // Neighbouring pairs with the same opening are one rectangle (no collinear split vertices).
  std::vector<Row> rows;
  for (const Row& r : open_rows(beam, cp)) {
    if (!rows.empty() && rows.back().last_pair + 1 == r.pair && rows.back().u0 == r.u0 && rows.back().u1 == r.u1 &&
        rows.back().v1 == r.v0) {
      rows.back().v1 = r.v1;
      rows.back().last_pair = r.pair;
    } else {
      rows.push_back(r);
    }
  }
  const bool along_x = mlc_along_x(beam);
  std::vector<Cap> caps;
  std::map<std::pair<double, double>, std::uint32_t> index;  // (u, v) -> point of the current cap
  auto point = [&](double u, double v) {
    auto [it, fresh] = index.try_emplace({u, v}, std::uint32_t(caps.back().points.size()));
    if (fresh) caps.back().points.push_back(along_x ? glm::dvec2(u, v) : glm::dvec2(v, u));
    return it->second;
  };
  auto overlaps = [](const Row& a, const Row& b) {
    return b.pair == a.last_pair + 1 && std::min(a.u1, b.u1) > std::max(a.u0, b.u0);
  };
  // The u values on one horizontal edge of row r: its ends and the ends of the neighbour that
  // fall inside it.
  auto edge_us = [](const Row& r, const Row* neighbour) {
    std::vector<double> us{r.u0, r.u1};
    if (neighbour)
      for (double u : {neighbour->u0, neighbour->u1})
        if (u > r.u0 && u < r.u1) us.push_back(u);
    std::sort(us.begin(), us.end());
    return us;
  };
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    const Row* below = k > 0 && overlaps(rows[k - 1], r) ? &rows[k - 1] : nullptr;
    const Row* above = k + 1 < rows.size() && overlaps(r, rows[k + 1]) ? &rows[k + 1] : nullptr;
    if (!below) {
      caps.emplace_back();
      index.clear();
    }
    const std::vector<double> bottom = edge_us(r, below), top = edge_us(r, above);
    // Zip the two parallel edges into triangles, each with vertices on both edges.
    std::size_t i = 0, j = 0;
    while (i + 1 < bottom.size() || j + 1 < top.size()) {
      const bool advance_bottom = j + 1 >= top.size() || (i + 1 < bottom.size() && bottom[i + 1] <= top[j + 1]);
      std::array<std::uint32_t, 3> t;
      if (advance_bottom) {
        t = {point(bottom[i], r.v0), point(bottom[i + 1], r.v0), point(top[j], r.v1)};
        ++i;
      } else {
        t = {point(bottom[i], r.v0), point(top[j + 1], r.v1), point(top[j], r.v1)};
        ++j;
      }
      caps.back().triangles.push_back(t);
    }
  }
  // Counter-clockwise in (x, y); the (u, v) -> (x, y) swap of an MLCY mirrors the winding.
  for (Cap& cap : caps)
    for (auto& t : cap.triangles) {
      const glm::dvec2 a = cap.points[t[0]], b = cap.points[t[1]], c = cap.points[t[2]];
      if ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) < 0.0) std::swap(t[1], t[2]);
    }
  return caps;
}

}  // namespace

const char* to_string(PatientPosition position) { return axes_of(position).code; }

std::optional<PatientPosition> parse_patient_position(std::string_view code) {
  while (!code.empty() && (code.front() == ' ' || code.front() == '\0')) code.remove_prefix(1);
  while (!code.empty() && (code.back() == ' ' || code.back() == '\0')) code.remove_suffix(1);
  for (const auto& a : kPositions)
    if (code == a.code) return a.position;
  return std::nullopt;
}

glm::dmat3 table_top_to_patient(PatientPosition position) {
  const PositionAxes& a = axes_of(position);
  // Rows of the LPS-from-table matrix are the LPS axes (left, posterior, head) in table-top
  // coordinates; glm is column-major, so build the transpose's columns and transpose.
  return glm::transpose(glm::dmat3(a.left, -a.anterior, a.head));
}

std::string Beam::validate(bool require_open) const {
  std::ostringstream why;
  if (!finite(sad_mm) || !(sad_mm > 0.0)) {
    why << "source-axis distance (SAD) must be a positive number of mm (got " << sad_mm << ")";
    return why.str();
  }
  if (control_points.empty()) return "no control points";
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(color[a]) || color[a] < 0.f || color[a] > 1.f) return "colour must lie in 0..1";
  if (!std::isfinite(surface_opacity) || surface_opacity < 0.f || surface_opacity > 1.f)
    return "surface opacity must lie in 0..1";
  if (!std::isfinite(tint_strength) || tint_strength < 0.f || tint_strength > 1.f)
    return "tint strength must lie in 0..1";
  if (mlc) {
    const auto& b = mlc->boundaries_mm;
    if (b.size() < 2) return "MLC needs at least one leaf pair (two leaf position boundaries)";
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (!finite(b[i]) || std::abs(b[i]) > kMaxCollimatorMm) {
        why << "MLC leaf position boundary " << i + 1 << " (" << b[i] << " mm) is not within ±"
            << kMaxCollimatorMm << " mm";
        return why.str();
      }
      if (i > 0 && !(b[i] > b[i - 1])) {
        why << "MLC leaf position boundaries must increase (boundary " << i + 1 << ": " << b[i]
            << " mm after " << b[i - 1] << " mm)";
        return why.str();
      }
    }
  }
  for (std::size_t c = 0; c < control_points.size(); ++c) {
    const BeamControlPoint& cp = control_points[c];
    auto not_finite = [&](const char* what) {
      why << what << " of control point " << c << " is not a finite number";
      return why.str();
    };
    if (!finite(cp.gantry_deg)) return not_finite("gantry angle");
    if (!finite(cp.collimator_deg)) return not_finite("collimator (beam limiting device) angle");
    if (!finite(cp.couch_deg)) return not_finite("couch (patient support) angle");
    if (!finite(cp.table_top_pitch_deg) || !finite(cp.table_top_roll_deg)) return not_finite("table top pitch/roll angle");
    for (int a = 0; a < 3; ++a)
      if (!finite(cp.isocenter_mm[a])) return not_finite("isocentre position");
    const std::pair<double, double> jaws[2] = {{cp.x1_mm, cp.x2_mm}, {cp.y1_mm, cp.y2_mm}};
    for (int a = 0; a < 2; ++a) {
      const auto [lo, hi] = jaws[a];
      const char* n1 = a == 0 ? "X1" : "Y1";
      const char* n2 = a == 0 ? "X2" : "Y2";
      if (std::isnan(lo) || std::isnan(hi)) {
        why << "jaw " << n1 << "/" << n2 << " of control point " << c << " is not a number";
        return why.str();
      }
      for (double v : {lo, hi})
        if (std::isfinite(v) && std::abs(v) > kMaxCollimatorMm) {
          why << "jaw " << (v == lo ? n1 : n2) << " of control point " << c << " at " << v
              << " mm is beyond any collimator (±" << kMaxCollimatorMm << " mm)";
          return why.str();
        }
      if (lo > hi) {
        why << "jaw " << n1 << " (" << lo << " mm) lies past " << n2 << " (" << hi << " mm) in control point " << c;
        return why.str();
      }
      // Without a jaw on this axis only an MLC bounds the field (its leaves along their travel,
      // its outermost boundaries across it).
      if ((std::isinf(lo) || std::isinf(hi)) && !mlc) {
        why << "no " << (a == 0 ? "X" : "Y") << " jaws and no MLC: the field is unbounded";
        return why.str();
      }
    }
    if (mlc) {
      const std::size_t n = mlc->pairs();
      if (cp.leaves_mm.size() != 2 * n) {
        why << "control point " << c << " has " << cp.leaves_mm.size() << " leaf positions, the MLC's "
            << n << " pairs need " << 2 * n;
        return why.str();
      }
      for (std::size_t i = 0; i < 2 * n; ++i) {
        const double v = cp.leaves_mm[i];
        if (!finite(v) || std::abs(v) > kMaxCollimatorMm) {
          why << "leaf " << (i % n) + 1 << " of bank " << (i < n ? 1 : 2) << " in control point " << c << " at " << v
              << " mm is outside any leaf travel (±" << kMaxCollimatorMm << " mm)";
          return why.str();
        }
      }
      for (std::size_t i = 0; i < n; ++i)
        if (cp.leaves_mm[i] > cp.leaves_mm[n + i] + 1e-6) {
          why << "leaf pair " << i + 1 << " in control point " << c << ": bank 1 at " << cp.leaves_mm[i]
              << " mm lies past bank 2 at " << cp.leaves_mm[n + i] << " mm";
          return why.str();
        }
    } else if (!cp.leaves_mm.empty()) {
      why << "control point " << c << " has leaf positions but the beam has no MLC";
      return why.str();
    }
  }
  bool opens = !require_open;
  for (std::size_t c = 0; c < shown_control_points() && !opens; ++c)
    opens = open_field_area_mm2(*this, control_points[c]) > 0.0;
  if (!opens)
    return arc ? "no control point opens a field (jaws and MLC closed)"
               : "the field is closed: jaws and MLC open nothing in the control point shown";
  return {};
}

BeamFrame beam_frame(const Beam& beam, const BeamControlPoint& cp) {
  BeamFrame f;
  const glm::dmat3 bld_to_fixed = rot_y(cp.gantry_deg) * rot_z(cp.collimator_deg);
  const glm::dmat3 fixed_to_table =
      glm::transpose(rot_x(cp.table_top_pitch_deg) * rot_y(cp.table_top_roll_deg)) * glm::transpose(rot_z(cp.couch_deg));
  f.rotation = table_top_to_patient(beam.patient_position) * fixed_to_table * bld_to_fixed;
  f.isocenter_mm = cp.isocenter_mm;
  f.source_mm = cp.isocenter_mm + f.rotation * glm::dvec3(0.0, 0.0, beam.sad_mm);
  f.axis = f.rotation * glm::dvec3(0.0, 0.0, -1.0);
  return f;
}

std::vector<FieldRect> open_field(const Beam& beam, const BeamControlPoint& cp) {
  std::vector<FieldRect> out;
  const bool along_x = mlc_along_x(beam);
  for (const Row& r : open_rows(beam, cp))
    out.push_back(along_x ? FieldRect{r.u0, r.u1, r.v0, r.v1} : FieldRect{r.v0, r.v1, r.u0, r.u1});
  return out;
}

double open_field_area_mm2(const Beam& beam, const BeamControlPoint& cp) {
  double area = 0.0;
  for (const FieldRect& r : open_field(beam, cp)) area += (r.x1 - r.x0) * (r.y1 - r.y0);
  return area;
}

TriangleMesh beam_surface(const Beam& beam, int index, const glm::dvec3& lo, const glm::dvec3& hi) {
  TriangleMesh mesh;
  mesh.name = beam.name.empty() ? "beam " + std::to_string(beam.number) : beam.name;
  mesh.rgba = glm::vec4(beam.color, beam.show_surface ? beam.surface_opacity : 0.f);
  mesh.beam = index;
  const double sad = beam.sad_mm;
  for (std::size_t c = 0; c < beam.shown_control_points() && c < beam.control_points.size(); ++c) {
    const BeamControlPoint& cp = beam.control_points[c];
    const BeamFrame frame = beam_frame(beam, cp);
    // Depths (distance from the source along the central axis) of the planes enclosing the box.
    double d_near = std::numeric_limits<double>::max(), d_far = std::numeric_limits<double>::lowest();
    for (int k = 0; k < 8; ++k) {
      const glm::dvec3 corner((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
      const double d = glm::dot(corner - frame.source_mm, frame.axis);
      d_near = std::min(d_near, d);
      d_far = std::max(d_far, d);
    }
    // A source inside the box: start just below it (the apex itself would be a degenerate cap).
    d_near = std::max(d_near, 1e-3 * sad);
    if (!(d_far > d_near)) continue;
    for (const Cap& cap : field_caps(beam, cp)) {
      const auto first = std::uint32_t(mesh.vertices.size());
      const auto n = std::uint32_t(cap.points.size());
      for (double d : {d_near, d_far})
        for (const glm::dvec2& p : cap.points) {
          const glm::dvec3 bld(p.x * d / sad, p.y * d / sad, sad - d);
          mesh.vertices.push_back(glm::vec3(frame.isocenter_mm + frame.rotation * bld));
        }
      // Near cap faces the source (+Z_b, outward), the far cap away from it.
      std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_uses;
      for (const auto& t : cap.triangles) {
        mesh.triangles.push_back({first + t[0], first + t[1], first + t[2]});
        mesh.triangles.push_back({first + n + t[0], first + n + t[2], first + n + t[1]});
        for (int e = 0; e < 3; ++e) {
          const std::uint32_t a = t[e], b = t[(e + 1) % 3];
          ++edge_uses[{std::min(a, b), std::max(a, b)}];
        }
      }
      // Side walls on the outline: the cap edges used by one triangle, taken in that triangle's
      // (counter-clockwise) direction, so the outside lies to their right.
      for (const auto& t : cap.triangles)
        for (int e = 0; e < 3; ++e) {
          const std::uint32_t a = t[e], b = t[(e + 1) % 3];
          if (edge_uses[{std::min(a, b), std::max(a, b)}] != 1) continue;
          const std::uint32_t an = first + a, bn = first + b, af = first + n + a, bf = first + n + b;
          mesh.triangles.push_back({an, bf, bn});
          mesh.triangles.push_back({an, af, bf});
        }
    }
  }
  return mesh;
}

}  // namespace rvx
