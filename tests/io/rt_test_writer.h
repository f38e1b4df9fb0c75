#pragma once
// Writes RT Plans and RT Structure Sets with DCMTK for the tests. Values are written as text, so
// a test can write what no planning system should ("NaN", "abc", a missing attribute).
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rvx::test {

struct PlanDevice {
  std::string type;  // X, Y, ASYMX, ASYMY, MLCX, MLCY
  int pairs = 1;
  std::string boundaries;  // LeafPositionBoundaries, MLC only
};

struct PlanControlPoint {
  // Absent (nullopt): the attribute is not written (the previous control point's value holds).
  std::optional<std::string> gantry, collimator, couch, isocenter, weight;
  std::map<std::string, std::string> positions;  // device type -> LeafJawPositions
};

struct PlanBeam {
  int number = 1;
  std::string name = "beam";
  std::string type = "STATIC";
  std::string radiation = "PHOTON";
  std::string machine = "TestLinac";
  std::optional<std::string> sad = "1000";
  std::optional<int> setup = 1;  // ReferencedPatientSetupNumber
  std::vector<PlanDevice> devices;
  std::vector<PlanControlPoint> control_points;
  std::optional<int> declared_control_points;  // default: the count written
};

struct PlanSpec {
  std::string label = "TestPlan";
  std::string sop_class = "1.2.840.10008.5.1.4.1.1.481.5";  // RT Plan Storage
  std::string modality = "RTPLAN";
  std::string frame_of_reference_uid = "1.2.826.0.1.3680043.9.7777.9";
  std::map<int, std::string> setups{{1, "HFS"}};  // PatientSetupNumber -> PatientPosition
  std::vector<PlanBeam> beams;
  bool write_beam_sequence = true;
};

// Writes the file; throws std::runtime_error on failure (a broken fixture).
void write_rt_plan(const std::string& path, const PlanSpec& spec);

// A static jaw beam: gantry/collimator/couch angles, isocentre and X1 X2 Y1 Y2 as text.
PlanBeam jaw_plan_beam(int number, const std::string& name, double gantry, double collimator, double couch,
                       const std::string& isocenter, const std::string& jaws);

struct StructContour {
  std::string type = "CLOSED_PLANAR";
  std::vector<double> points;  // x, y, z triples (LPS mm)
};

struct StructRoi {
  int number = 1;
  std::string name = "roi";
  std::string color = "255\\0\\0";  // empty: ROIDisplayColor omitted
  std::string interpreted_type = "ORGAN";
  std::optional<std::string> frame_of_reference_uid;  // default: the structure set's
  std::vector<StructContour> contours;
};

struct StructSpec {
  std::string sop_class = "1.2.840.10008.5.1.4.1.1.481.3";  // RT Structure Set Storage
  std::string modality = "RTSTRUCT";
  std::string label = "TestStructures";
  std::string frame_of_reference_uid = "1.2.826.0.1.3680043.9.7777.9";
  std::vector<StructRoi> rois;
  bool write_roi_contours = true;
};

void write_rt_struct(const std::string& path, const StructSpec& spec);

}  // namespace rvx::test
