#pragma once
// A radiotherapy beam in IEC 61217 geometry and the closed surface the caster draws for it.
// docs/radiotherapy.md has the conventions with a table and a figure.
//
// Coordinate systems (IEC 61217, all right-handed, every rotation right-handed about the
// positive axis, i.e. clockwise seen from the origin looking along the axis):
//   beam limiting device (b)  origin at the isocentre, Z_b toward the source; the jaws X1, X2,
//                             Y1, Y2 and the leaves are positions along X_b / Y_b at the
//                             isocentre plane (Z_b = 0).
//   gantry (g)                p_g = Rz(collimator) p_b
//   fixed (f)                 p_f = Ry(gantry) p_g: X_f to the right of an observer at the foot
//                             of the couch facing the gantry, Y_f toward the gantry, Z_f up.
//   patient support (s)       p_f = Rz(couch) p_s (couch rotation about the vertical through the
//                             isocentre)
//   table top (t)             p_s = Rx(pitch) Ry(roll) p_t (table top eccentric rotation and
//                             translations are not modelled: the plan gives the isocentre in
//                             patient coordinates)
//   patient (DICOM LPS)       p_lps = isocentre + P(position) p_t, P from the patient position
//                             (HFS: X_t = patient left, Y_t = head, Z_t = anterior).
// For HFS, gantry 0 is a beam from anterior travelling posterior (+y) and gantry 90 enters from
// the patient's left (travelling −x).
#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/mesh.h"

namespace rvx {

// DICOM Patient Position (0018,5100) codes understood for treatment set-up.
enum class PatientPosition { hfs, hfp, ffs, ffp, hfdr, hfdl, ffdr, ffdl };
const char* to_string(PatientPosition position);  // "HFS", ...
// The DICOM code (surrounding blanks ignored); nullopt for anything else (SITTING, LFP, ...).
std::optional<PatientPosition> parse_patient_position(std::string_view code);
// Rotation taking IEC table-top directions to patient LPS directions for `position`.
glm::dmat3 table_top_to_patient(PatientPosition position);

// Multileaf collimator geometry: N leaf pairs between N+1 boundaries (mm at the isocentre plane,
// increasing) across the direction the leaves travel.
struct MlcGeometry {
  enum class Axis { x, y };  // MLCX: leaves travel along X_b (boundaries along Y_b); MLCY: swapped
  Axis axis = Axis::x;
  std::vector<double> boundaries_mm;
  std::size_t pairs() const { return boundaries_mm.empty() ? 0 : boundaries_mm.size() - 1; }
  bool operator==(const MlcGeometry&) const = default;
};

// One control point: where the machine is and what the collimator opens.
struct BeamControlPoint {
  double gantry_deg = 0.0;
  double collimator_deg = 0.0;  // beam limiting device angle
  double couch_deg = 0.0;       // patient support angle
  double table_top_pitch_deg = 0.0, table_top_roll_deg = 0.0;
  glm::dvec3 isocenter_mm{0.0};  // LPS
  // Jaws at the isocentre plane; a beam without X (or Y) jaws has them at ±infinity and relies
  // on the MLC there.
  double x1_mm = -50.0, x2_mm = 50.0, y1_mm = -50.0, y2_mm = 50.0;
  // 2N leaf positions (mm, along the travel axis): bank 1 (the negative side, leaves 1..N) then
  // bank 2; empty when the beam has no MLC.
  std::vector<double> leaves_mm;
  double cumulative_meterset_weight = 0.0;
  bool operator==(const BeamControlPoint&) const = default;
};

// Plausible limits: no treatment machine has a jaw or leaf 500 mm off axis at the isocentre.
inline constexpr double kMaxCollimatorMm = 500.0;

struct Beam {
  std::string name;
  int number = 0;
  std::string type = "STATIC";          // STATIC or DYNAMIC (BeamType)
  std::string radiation_type = "PHOTON";
  std::string machine;                  // TreatmentMachineName
  std::string plan_label;               // RTPlanLabel of the plan it comes from; empty: none
  double sad_mm = 1000.0;               // source to isocentre
  PatientPosition patient_position = PatientPosition::hfs;
  std::optional<MlcGeometry> mlc;
  std::vector<BeamControlPoint> control_points;  // at least one

  // How it is drawn.
  glm::vec3 color{0.f, 1.f, 0.f};  // green, as in the seed paper
  bool show_surface = true;
  float surface_opacity = 0.25f;   // of one crossing of the beam's boundary
  bool highlight = true;           // tint the anatomy inside
  float tint_strength = 0.35f;     // 0: none, 1: samples take the beam's colour
  bool arc = false;                // all control points (swept field) instead of the first

  // Empty if usable; otherwise the first problem, naming the field (SAD, jaw X1, leaf 12 of
  // bank 2, gantry angle of control point 3, ...). require_open: the control points shown must
  // open a field (a dynamic beam may start closed; it is then shown only as an arc).
  std::string validate(bool require_open = true) const;
  // The control points drawn: the first, or all of them for an arc.
  std::size_t shown_control_points() const { return arc ? control_points.size() : 1; }
  bool operator==(const Beam&) const = default;
};

// A beam's frame for one control point: rotation b -> LPS and the positions it places.
struct BeamFrame {
  glm::dmat3 rotation{1.0};   // IEC beam limiting device directions -> LPS directions
  glm::dvec3 isocenter_mm{0.0};
  glm::dvec3 source_mm{0.0};
  glm::dvec3 axis{0.0};       // unit, source -> isocentre (the direction the beam travels)
  // LPS position of the point (x_b, y_b) at the isocentre plane.
  glm::dvec3 at_isocenter_plane(double x_b, double y_b) const {
    return isocenter_mm + rotation * glm::dvec3(x_b, y_b, 0.0);
  }
};
BeamFrame beam_frame(const Beam& beam, const BeamControlPoint& cp);

// The open field of a control point at the isocentre plane, as rectangles in BLD (x, y) mm:
// one per open leaf pair clipped to the jaws (the jaw rectangle without an MLC). Closed pairs
// and pairs behind the jaws give none.
struct FieldRect {
  double x0, x1, y0, y1;
};
std::vector<FieldRect> open_field(const Beam& beam, const BeamControlPoint& cp);
double open_field_area_mm2(const Beam& beam, const BeamControlPoint& cp);

// The beam's surface in LPS: for each shown control point the divergent field (the jaw
// rectangle, or the outline of adjacent open leaf pairs, one closed piece per separate opening)
// between the two planes normal to the central axis that enclose the box [lo, hi], i.e. cut to
// the span where the beam meets the scene. Closed, consistently oriented (normals outward),
// watertight (0 open edges). Empty when the beam points away from the box or opens nothing.
// The mesh has the beam's colour and surface opacity; its `beam` is `index`.
TriangleMesh beam_surface(const Beam& beam, int index, const glm::dvec3& lo, const glm::dvec3& hi);

}  // namespace rvx
