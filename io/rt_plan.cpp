#include "io/rt_plan.h"

#include "io/dicom_attributes.h"
#include "io/name_selection.h"

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmrt/drtplan.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace rvx {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using dicom::trimmed;

// A decimal-string attribute through its dcmrt getter (pos -1: all values): absent, or the
// values, or an error naming the attribute when a value is not a number.
struct Decimals {
  bool present = false;
  std::vector<double> values;
  std::string problem;
};

template <class Getter>
Decimals decimals(Getter get, const char* attribute) {
  OFString text;
  Decimals d;
  if (get(text).bad() || trimmed(text).empty()) return d;
  d.present = true;
  auto parsed = dicom::parse_decimals(trimmed(text));
  if (!parsed) d.problem = std::string(attribute) + " '" + trimmed(text) + "' is not a number";
  else d.values = std::move(*parsed);
  return d;
}

struct DeviceInfo {
  std::string type;  // X, Y, ASYMX, ASYMY, MLCX, MLCY
  int pairs = 0;
  std::vector<double> boundaries;
};

bool is_x_jaw(const std::string& t) { return t == "X" || t == "ASYMX"; }
bool is_y_jaw(const std::string& t) { return t == "Y" || t == "ASYMY"; }
bool is_mlc(const std::string& t) { return t == "MLCX" || t == "MLCY"; }

// Reads one beam; the error names the beam and the attribute, the caller adds the file.
Result<Beam> read_beam(DRTBeamSequence::Item& item, std::size_t index, const std::map<int, std::string>& setups,
                       const std::string& ct_position, std::vector<std::string>& notes) {
  Beam beam;
  OFString s;
  Sint32 number = 0;
  if (item.getBeamNumber(number).bad()) return Error{"beam " + std::to_string(index + 1) + " has no BeamNumber"};
  beam.number = int(number);
  item.getBeamName(s);
  beam.name = trimmed(s);
  const std::string who = "beam " + std::to_string(beam.number) + (beam.name.empty() ? "" : " '" + beam.name + "'");
  auto fail = [&](const std::string& why) { return Error{who + ": " + why}; };
  item.getBeamType(s);
  beam.type = trimmed(s);
  if (beam.type.empty()) beam.type = "STATIC";
  if (beam.type != "STATIC" && beam.type != "DYNAMIC") return fail("unknown BeamType '" + beam.type + "'");
  item.getRadiationType(s);
  beam.radiation_type = trimmed(s);
  item.getTreatmentMachineName(s);
  beam.machine = trimmed(s);
  const Decimals sad = decimals([&](OFString& t) { return item.getSourceAxisDistance(t, -1); }, "SourceAxisDistance");
  if (!sad.problem.empty()) return fail(sad.problem);
  if (sad.present) beam.sad_mm = sad.values[0];

  // Patient position: the set-up the beam refers to, the plan's only set-up, or the CT's.
  std::string position;
  Sint32 setup = 0;
  if (item.getReferencedPatientSetupNumber(setup).good() && setups.count(int(setup)))
    position = setups.at(int(setup));
  else if (setups.size() == 1)
    position = setups.begin()->second;
  else if (!ct_position.empty())
    position = ct_position;
  if (position.empty()) {
    notes.push_back(who + ": no patient position in the plan or the CT; HFS assumed");
    position = "HFS";
  }
  const auto pos = parse_patient_position(position);
  if (!pos) return fail("patient position '" + position + "' is not one of HFS, HFP, FFS, FFP, HFDR, HFDL, FFDR, FFDL");
  beam.patient_position = *pos;

  // Beam limiting devices.
  std::vector<DeviceInfo> devices;
  auto& bld = item.getBeamLimitingDeviceSequence();
  if (bld.getNumberOfItems() == 0) return fail("no BeamLimitingDeviceSequence (300A,00B6): the field is unknown");
  for (std::size_t k = 0; k < bld.getNumberOfItems(); ++k) {
    auto& d = bld.getItem(k);
    DeviceInfo info;
    d.getRTBeamLimitingDeviceType(s);
    info.type = trimmed(s);
    if (!is_x_jaw(info.type) && !is_y_jaw(info.type) && !is_mlc(info.type))
      return fail("unknown RTBeamLimitingDeviceType '" + info.type + "'");
    for (const auto& other : devices)
      if (other.type == info.type || (is_mlc(other.type) && is_mlc(info.type)) ||
          (is_x_jaw(other.type) && is_x_jaw(info.type)) || (is_y_jaw(other.type) && is_y_jaw(info.type)))
        return fail("two beam limiting devices of one kind (" + other.type + ", " + info.type + ") are not supported");
    Sint32 pairs = 0;
    if (d.getNumberOfLeafJawPairs(pairs).bad() || pairs < 1)
      return fail(info.type + ": missing or invalid NumberOfLeafJawPairs");
    info.pairs = int(pairs);
    if (!is_mlc(info.type) && info.pairs != 1) return fail(info.type + ": a jaw has one pair, not " + std::to_string(pairs));
    if (is_mlc(info.type)) {
      const Decimals b = decimals([&](OFString& t) { return d.getLeafPositionBoundaries(t, -1); }, "LeafPositionBoundaries");
      if (!b.problem.empty()) return fail(info.type + ": " + b.problem);
      if (b.values.size() != std::size_t(info.pairs) + 1)
        return fail(info.type + ": " + std::to_string(b.values.size()) + " LeafPositionBoundaries for " +
                    std::to_string(info.pairs) + " leaf pairs (needs " + std::to_string(info.pairs + 1) + ")");
      info.boundaries = b.values;
      MlcGeometry mlc;
      mlc.axis = info.type == "MLCX" ? MlcGeometry::Axis::x : MlcGeometry::Axis::y;
      mlc.boundaries_mm = info.boundaries;
      beam.mlc = mlc;
    }
    devices.push_back(info);
  }

  // Control points.
  auto& cps = item.getControlPointSequence();
  if (cps.getNumberOfItems() == 0) return fail("no ControlPointSequence (300A,0111)");
  Sint32 declared = 0;
  if (item.getNumberOfControlPoints(declared).good() && std::size_t(declared) != cps.getNumberOfItems())
    return fail("NumberOfControlPoints is " + std::to_string(declared) + " but the ControlPointSequence holds " +
                std::to_string(cps.getNumberOfItems()));
  BeamControlPoint state;
  state.x1_mm = state.y1_mm = -kInf;
  state.x2_mm = state.y2_mm = kInf;
  for (std::size_t c = 0; c < cps.getNumberOfItems(); ++c) {
    auto& cp = cps.getItem(c);
    const std::string at = "control point " + std::to_string(c) + ": ";
    struct Angle {
      const char* attribute;
      double* value;
      Decimals read;
    };
    Angle angles[] = {
        {"GantryAngle", &state.gantry_deg, decimals([&](OFString& t) { return cp.getGantryAngle(t, -1); }, "GantryAngle")},
        {"BeamLimitingDeviceAngle", &state.collimator_deg,
         decimals([&](OFString& t) { return cp.getBeamLimitingDeviceAngle(t, -1); }, "BeamLimitingDeviceAngle")},
        {"PatientSupportAngle", &state.couch_deg,
         decimals([&](OFString& t) { return cp.getPatientSupportAngle(t, -1); }, "PatientSupportAngle")},
    };
    for (Angle& a : angles) {
      if (!a.read.problem.empty()) return fail(at + a.read.problem);
      if (a.read.present) *a.value = a.read.values[0];
      else if (c == 0) return fail(at + "no " + a.attribute + " (required in the first control point)");
    }
    Float32 f = 0.f;
    if (cp.getTableTopPitchAngle(f).good()) state.table_top_pitch_deg = double(f);
    if (cp.getTableTopRollAngle(f).good()) state.table_top_roll_deg = double(f);
    const Decimals iso = decimals([&](OFString& t) { return cp.getIsocenterPosition(t, -1); }, "IsocenterPosition");
    if (!iso.problem.empty()) return fail(at + iso.problem);
    if (iso.present) {
      if (iso.values.size() != 3) return fail(at + "IsocenterPosition has " + std::to_string(iso.values.size()) + " values, not 3");
      state.isocenter_mm = {iso.values[0], iso.values[1], iso.values[2]};
    } else if (c == 0) {
      return fail(at + "no IsocenterPosition (required in the first control point)");
    }
    const Decimals weight =
        decimals([&](OFString& t) { return cp.getCumulativeMetersetWeight(t, -1); }, "CumulativeMetersetWeight");
    if (!weight.problem.empty()) return fail(at + weight.problem);
    if (weight.present) state.cumulative_meterset_weight = weight.values[0];

    std::set<std::string> given;
    auto& positions = cp.getBeamLimitingDevicePositionSequence();
    for (std::size_t k = 0; k < positions.getNumberOfItems(); ++k) {
      auto& p = positions.getItem(k);
      p.getRTBeamLimitingDeviceType(s);
      const std::string type = trimmed(s);
      const auto dev = std::find_if(devices.begin(), devices.end(), [&](const DeviceInfo& d) { return d.type == type; });
      if (dev == devices.end())
        return fail(at + "positions for '" + type + "', which the BeamLimitingDeviceSequence does not list");
      const Decimals v = decimals([&](OFString& t) { return p.getLeafJawPositions(t, -1); }, "LeafJawPositions");
      if (!v.problem.empty()) return fail(at + type + " " + v.problem);
      if (v.values.size() != 2 * std::size_t(dev->pairs))
        return fail(at + type + " has " + std::to_string(v.values.size()) + " LeafJawPositions, its " +
                    std::to_string(dev->pairs) + " pairs need " + std::to_string(2 * dev->pairs));
      if (is_x_jaw(type)) {
        state.x1_mm = v.values[0];
        state.x2_mm = v.values[1];
      } else if (is_y_jaw(type)) {
        state.y1_mm = v.values[0];
        state.y2_mm = v.values[1];
      } else {
        state.leaves_mm = v.values;
      }
      given.insert(type);
    }
    if (c == 0)
      for (const auto& d : devices)
        if (!given.count(d.type)) return fail(at + "no LeafJawPositions for " + d.type + " (required in the first control point)");
    beam.control_points.push_back(state);
  }
  if (auto why = beam.validate(/*require_open=*/beam.type == "STATIC"); !why.empty()) return fail(why);
  return beam;
}

}  // namespace

std::string RtPlan::machines() const {
  std::vector<std::string> names;
  for (const auto& b : beams)
    if (!b.machine.empty() && std::find(names.begin(), names.end(), b.machine) == names.end()) names.push_back(b.machine);
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

Result<RtPlan> read_rt_plan(const std::string& path, const std::string& ct_patient_position) {
  auto file = dicom::load_object(path, {UID_RTPlanStorage, "RTPLAN", "an RT Plan"});
  if (!file) return file.error_value();
  DcmDataset* ds = file.value()->getDataset();
  DRTPlanIOD iod;
  if (const OFCondition r = iod.read(*ds); r.bad())
    return Error{path + ": cannot read the RT Plan (" + std::string(r.text()) + ")"};

  RtPlan plan;
  plan.path = path;
  OFString s;
  iod.getRTPlanLabel(s);
  plan.label = trimmed(s);
  iod.getRTPlanName(s);
  plan.name = trimmed(s);
  iod.getApprovalStatus(s);
  plan.approval = trimmed(s);
  iod.getFrameOfReferenceUID(s);
  plan.frame_of_reference_uid = trimmed(s);

  std::map<int, std::string> setups;
  auto& ps = iod.getPatientSetupSequence();
  for (std::size_t k = 0; k < ps.getNumberOfItems(); ++k) {
    Sint32 n = 0;
    if (ps.getItem(k).getPatientSetupNumber(n).bad()) return Error{path + ": PatientSetupSequence item " + std::to_string(k + 1) + " has no PatientSetupNumber"};
    ps.getItem(k).getPatientPosition(s);
    std::string code = trimmed(s);
    if (code.empty()) {
      // PatientAdditionalPosition replaces it for set-ups the codes do not describe.
      ps.getItem(k).getPatientAdditionalPosition(s);
      return Error{path + ": patient set-up " + std::to_string(n) + " has no PatientPosition" +
                   (trimmed(s).empty() ? "" : " (additional position '" + trimmed(s) + "' is not supported)")};
    }
    setups[int(n)] = code;
  }

  auto& beams = iod.getBeamSequence();
  if (beams.getNumberOfItems() == 0)
    return Error{path + ": no BeamSequence (300A,00B0): the plan has no external beams"};
  std::set<int> numbers;
  for (std::size_t k = 0; k < beams.getNumberOfItems(); ++k) {
    auto beam = read_beam(beams.getItem(k), k, setups, ct_patient_position, plan.notes);
    if (!beam) return Error{path + ": " + beam.error()};
    if (!numbers.insert(beam->number).second)
      return Error{path + ": two beams have BeamNumber " + std::to_string(beam->number)};
    beam->plan_label = plan.label;
    plan.beams.push_back(std::move(beam.value()));
  }
  return plan;
}

Status filter_beams(RtPlan& plan, const std::string& filter) {
  std::vector<Beam> kept;
  std::set<std::size_t> chosen;
  for (const std::string& entry : selection_entries(filter)) {
    bool found = false;
    for (std::size_t b = 0; b < plan.beams.size(); ++b)
      if (selects(entry, plan.beams[b].name, plan.beams[b].number)) {
        chosen.insert(b);
        found = true;
      }
    if (!found) {
      std::string names;
      for (const auto& b : plan.beams)
        names += (names.empty() ? "" : ", ") + std::to_string(b.number) + " '" + b.name + "'";
      return Error{plan.path + ": no beam '" + entry + "' (the plan has " + names + ")"};
    }
  }
  if (chosen.empty()) return Error{plan.path + ": the beam filter names no beam"};
  for (std::size_t b : chosen) kept.push_back(plan.beams[b]);
  plan.beams = std::move(kept);
  return Ok{};
}

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

std::string rt_plan_json(const RtPlan& plan) {
  nlohmann::json j;
  j["file"] = plan.path;
  j["label"] = plan.label;
  j["name"] = plan.name;
  j["approval"] = plan.approval;
  j["frame_of_reference_uid"] = plan.frame_of_reference_uid;
  j["machines"] = plan.machines();
  j["notes"] = plan.notes;
  j["beams"] = nlohmann::json::array();
  for (const Beam& b : plan.beams) {
    nlohmann::json jb;
    jb["number"] = b.number;
    jb["name"] = b.name;
    jb["type"] = b.type;
    jb["radiation_type"] = b.radiation_type;
    jb["machine"] = b.machine;
    jb["sad_mm"] = b.sad_mm;
    jb["patient_position"] = to_string(b.patient_position);
    if (b.mlc) {
      jb["mlc"] = {{"type", b.mlc->axis == MlcGeometry::Axis::x ? "MLCX" : "MLCY"},
                   {"leaf_pairs", b.mlc->pairs()},
                   {"leaf_position_boundaries_mm", b.mlc->boundaries_mm}};
    }
    jb["control_points"] = nlohmann::json::array();
    for (const BeamControlPoint& cp : b.control_points) {
      nlohmann::json jc;
      jc["gantry_deg"] = cp.gantry_deg;
      jc["collimator_deg"] = cp.collimator_deg;
      jc["couch_deg"] = cp.couch_deg;
      jc["table_top_pitch_deg"] = cp.table_top_pitch_deg;
      jc["table_top_roll_deg"] = cp.table_top_roll_deg;
      jc["isocenter_mm"] = {cp.isocenter_mm.x, cp.isocenter_mm.y, cp.isocenter_mm.z};
      // No jaw on an axis: null (the MLC bounds the field there).
      jc["jaws_mm"] = {{"x1", number_or_null(cp.x1_mm)}, {"x2", number_or_null(cp.x2_mm)},
                       {"y1", number_or_null(cp.y1_mm)}, {"y2", number_or_null(cp.y2_mm)}};
      if (!cp.leaves_mm.empty()) {
        const std::size_t n = cp.leaves_mm.size() / 2;
        jc["leaves_bank1_mm"] = std::vector<double>(cp.leaves_mm.begin(), cp.leaves_mm.begin() + long(n));
        jc["leaves_bank2_mm"] = std::vector<double>(cp.leaves_mm.begin() + long(n), cp.leaves_mm.end());
      }
      jc["cumulative_meterset_weight"] = cp.cumulative_meterset_weight;
      jc["open_area_mm2"] = open_field_area_mm2(b, cp);
      jb["control_points"].push_back(jc);
    }
    j["beams"].push_back(jb);
  }
  return j.dump(2);
}

std::string rt_plan_text(const RtPlan& plan) {
  std::ostringstream o;
  auto mm = [](double v) {
    std::ostringstream t;
    if (std::isfinite(v)) t << v;
    else t << "-";
    return t.str();
  };
  o << plan.path << "\n";
  o << "  plan label: " << plan.label << (plan.name.empty() ? "" : "  name: " + plan.name)
    << (plan.approval.empty() ? "" : "  approval: " + plan.approval) << "\n";
  o << "  treatment machine: " << (plan.machines().empty() ? "-" : plan.machines()) << "\n";
  if (!plan.frame_of_reference_uid.empty()) o << "  frame of reference: " << plan.frame_of_reference_uid << "\n";
  for (const auto& n : plan.notes) o << "  note: " << n << "\n";
  o << "  " << plan.beams.size() << " beam" << (plan.beams.size() == 1 ? "" : "s") << "\n";
  for (const Beam& b : plan.beams) {
    o << "  beam " << b.number << " '" << b.name << "': " << b.type << " " << b.radiation_type
      << ", SAD " << b.sad_mm << " mm, " << to_string(b.patient_position) << ", machine "
      << (b.machine.empty() ? "-" : b.machine) << ", " << b.control_points.size() << " control point"
      << (b.control_points.size() == 1 ? "" : "s");
    if (b.mlc)
      o << ", " << (b.mlc->axis == MlcGeometry::Axis::x ? "MLCX" : "MLCY") << " " << b.mlc->pairs() << " leaf pairs ("
        << b.mlc->boundaries_mm.front() << " .. " << b.mlc->boundaries_mm.back() << " mm)";
    o << "\n";
    for (std::size_t c = 0; c < b.control_points.size(); ++c) {
      const BeamControlPoint& cp = b.control_points[c];
      o << "    cp " << c << ": gantry " << cp.gantry_deg << ", collimator " << cp.collimator_deg << ", couch "
        << cp.couch_deg;
      if (cp.table_top_pitch_deg != 0.0 || cp.table_top_roll_deg != 0.0)
        o << ", pitch " << cp.table_top_pitch_deg << ", roll " << cp.table_top_roll_deg;
      o << " deg; iso (" << cp.isocenter_mm.x << ", " << cp.isocenter_mm.y << ", " << cp.isocenter_mm.z
        << ") mm; jaws X " << mm(cp.x1_mm) << " " << mm(cp.x2_mm) << ", Y " << mm(cp.y1_mm) << " " << mm(cp.y2_mm)
        << " mm; open " << open_field_area_mm2(b, cp) / 100.0 << " cm2; weight " << cp.cumulative_meterset_weight << "\n";
      if (!cp.leaves_mm.empty()) {
        const std::size_t n = cp.leaves_mm.size() / 2;
        o << "      bank 1:";
        for (std::size_t i = 0; i < n; ++i) o << " " << cp.leaves_mm[i];
        o << "\n      bank 2:";
        for (std::size_t i = 0; i < n; ++i) o << " " << cp.leaves_mm[n + i];
        o << "\n";
      }
    }
  }
  return o.str();
}

}  // namespace rvx
