// RT Plan import: the real plans (pydicom's test files, PyMedPhys' MLC plans in testdata/rt) and
// plans written here with DCMTK (many beams, an arc with dozens of control points and a 60-pair
// MLC, other patient positions, bad values). Expected numbers are those written into the files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/rt_plan.h"
#include "rt_test_writer.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;
const std::string kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";
const std::string kTestdata = RVX_TESTDATA_DIR;

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rvx_rt_plan_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string write(const test::PlanSpec& spec, const std::string& name) {
  const std::string path = temp_path(name);
  test::write_rt_plan(path, spec);
  return path;
}

// Varian Millennium 120: 60 pairs, 10 mm outside ±100 mm, 5 mm inside.
std::string millennium_boundaries() {
  std::string b;
  for (int v = -200; v <= 200;) {
    b += (b.empty() ? "" : "\\") + std::to_string(v);
    v += (v < -100 || v >= 100) ? 10 : 5;
  }
  return b;
}

TEST(RtPlanRead, PydicomPlan) {
  auto plan = read_rt_plan(kPydicom + "/rtplan.dcm");
  ASSERT_TRUE(plan) << plan.error();
  EXPECT_EQ(plan->label, "Plan1");
  EXPECT_EQ(plan->approval, "UNAPPROVED");
  EXPECT_EQ(plan->machines(), "unit001");
  ASSERT_EQ(plan->beams.size(), 1u);
  const Beam& b = plan->beams[0];
  EXPECT_EQ(b.number, 1);
  EXPECT_EQ(b.name, "Field 1");
  EXPECT_EQ(b.type, "STATIC");
  EXPECT_EQ(b.radiation_type, "PHOTON");
  EXPECT_EQ(b.sad_mm, 1000.0);
  EXPECT_EQ(b.patient_position, PatientPosition::hfs);
  EXPECT_FALSE(b.mlc);
  ASSERT_EQ(b.control_points.size(), 2u);
  const BeamControlPoint& cp = b.control_points[0];
  EXPECT_EQ(cp.gantry_deg, 0.0);
  EXPECT_EQ(cp.x1_mm, -100.0);
  EXPECT_EQ(cp.x2_mm, 100.0);
  EXPECT_EQ(cp.y1_mm, -100.0);
  EXPECT_EQ(cp.y2_mm, 100.0);
  EXPECT_NEAR(cp.isocenter_mm.x, 235.711172833292, 1e-9);
  EXPECT_NEAR(cp.isocenter_mm.y, 244.135437110782, 1e-9);
  EXPECT_NEAR(cp.isocenter_mm.z, -724.97815409918, 1e-9);
  // The second control point repeats the first's geometry (only its weight is given).
  EXPECT_EQ(b.control_points[1].isocenter_mm, cp.isocenter_mm);
  EXPECT_EQ(b.control_points[1].cumulative_meterset_weight, 1.0);
}

TEST(RtPlanRead, TruncatedPlanIsRefusedWhole) {
  const std::string path = kPydicom + "/rtplan_truncated.dcm";
  auto plan = read_rt_plan(path);
  ASSERT_FALSE(plan);
  EXPECT_NE(plan.error().find(path), std::string::npos) << plan.error();
  EXPECT_NE(plan.error().find("truncated"), std::string::npos) << plan.error();
}

TEST(RtPlanRead, OtherRtObjectsAreNamedAndRefused) {
  auto rs = read_rt_plan(kPydicom + "/rtstruct.dcm");
  ASSERT_FALSE(rs);
  EXPECT_NE(rs.error().find("RT Structure Set"), std::string::npos) << rs.error();
  auto rd = read_rt_plan(kPydicom + "/rtdose.dcm");
  ASSERT_FALSE(rd);
  EXPECT_NE(rd.error().find("RT Dose"), std::string::npos) << rd.error();
  auto ct = read_rt_plan(kPydicom + "/CT_small.dcm");
  ASSERT_FALSE(ct);
  EXPECT_NE(ct.error().find("not an RT Plan"), std::string::npos) << ct.error();
  auto missing = read_rt_plan(temp_path("no_such_plan.dcm"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("not found"), std::string::npos);
  const std::string text = temp_path("not_dicom.dcm");
  std::ofstream(text) << "plain text";
  EXPECT_FALSE(read_rt_plan(text));
}

TEST(RtPlanRead, PyMedPhysMlcPlans) {
  // ASYMY ±13 mm and an 80-pair MLCX (5 mm leaves from -200 mm) with pairs 36-45 at ±10 mm, the
  // others at ±20 mm: inside the Y jaws only pairs 38-43 (y -15..15) show, all at ±10 mm.
  auto plan = read_rt_plan(kTestdata + "/rt/24mm_x_20mm_rectangle.dcm");
  ASSERT_TRUE(plan) << plan.error();
  EXPECT_EQ(plan->label, "ARectangle");
  EXPECT_EQ(plan->machines(), "2619");
  ASSERT_EQ(plan->beams.size(), 1u);
  const Beam& b = plan->beams[0];
  EXPECT_EQ(b.name, "AP");
  ASSERT_TRUE(b.mlc);
  EXPECT_EQ(b.mlc->axis, MlcGeometry::Axis::x);
  EXPECT_EQ(b.mlc->pairs(), 80u);
  const BeamControlPoint& cp = b.control_points[0];
  EXPECT_TRUE(std::isinf(cp.x1_mm) && std::isinf(cp.x2_mm));  // no X jaws on this machine
  EXPECT_EQ(cp.y1_mm, -13.0);
  EXPECT_EQ(cp.y2_mm, 13.0);
  EXPECT_EQ(cp.leaves_mm.size(), 160u);
  EXPECT_DOUBLE_EQ(open_field_area_mm2(b, cp), 20.0 * 26.0);
  // The second control point inherits the leaves.
  EXPECT_EQ(b.control_points[1].leaves_mm, cp.leaves_mm);

  auto fff = read_rt_plan(kTestdata + "/rt/FFF_example.dcm");
  ASSERT_TRUE(fff) << fff.error();
  EXPECT_DOUBLE_EQ(open_field_area_mm2(fff->beams[0], fff->beams[0].control_points[0]), 20.0 * 24.0);
}

TEST(RtPlanRead, NineBeamsInTheirPatientSetups) {
  test::PlanSpec spec;
  spec.setups = {{1, "HFS"}, {2, "FFDL"}, {3, "HFP"}};
  for (int k = 0; k < 9; ++k) {
    auto beam = test::jaw_plan_beam(k + 1, "B" + std::to_string(k + 1), 40.0 * k, 5.0 * k, k == 8 ? 270 : 0,
                                    "1.5\\-2.5\\30", "-40\\45\\-35\\30");
    beam.setup = 1 + k % 3;
    spec.beams.push_back(beam);
  }
  auto plan = read_rt_plan(write(spec, "nine.dcm"));
  ASSERT_TRUE(plan) << plan.error();
  ASSERT_EQ(plan->beams.size(), 9u);
  for (int k = 0; k < 9; ++k) {
    const Beam& b = plan->beams[k];
    EXPECT_EQ(b.number, k + 1);
    EXPECT_EQ(b.name, "B" + std::to_string(k + 1));
    const PatientPosition setups[] = {PatientPosition::hfs, PatientPosition::ffdl, PatientPosition::hfp};
    EXPECT_EQ(b.patient_position, setups[k % 3]);
    EXPECT_NEAR(b.control_points[0].gantry_deg, 40.0 * k, 1e-9);
    EXPECT_NEAR(b.control_points[0].collimator_deg, 5.0 * k, 1e-9);
    EXPECT_EQ(b.control_points[0].isocenter_mm, glm::dvec3(1.5, -2.5, 30));
    EXPECT_EQ(b.control_points[0].x1_mm, -40);
    EXPECT_EQ(b.control_points[0].y2_mm, 30);
  }
  // Beam 3 (gantry 80) is HFP: the room's +X is the patient's right (−x) and up is posterior
  // (+y), so the beam's (−sin g, 0, −cos g) in the room is (sin g, −cos g, 0) in LPS.
  const BeamFrame hfp = beam_frame(plan->beams[2], plan->beams[2].control_points[0]);
  const double g = 80 * 3.14159265358979323846 / 180;
  EXPECT_NEAR(hfp.axis.x, std::sin(g), 1e-9);
  EXPECT_NEAR(hfp.axis.y, -std::cos(g), 1e-9);
  EXPECT_NEAR(hfp.axis.z, 0.0, 1e-9);
  auto picked = plan.value();
  ASSERT_TRUE(filter_beams(picked, "b3, 7"));
  ASSERT_EQ(picked.beams.size(), 2u);
  EXPECT_EQ(picked.beams[0].name, "B3");
  EXPECT_EQ(picked.beams[1].number, 7);
  auto none = plan.value();
  auto bad = filter_beams(none, "B3,Lateral");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("no beam 'Lateral'"), std::string::npos) << bad.error();
  EXPECT_NE(bad.error().find("9 'B9'"), std::string::npos) << bad.error();
}

TEST(RtPlanRead, ArcWithNinetyControlPointsAndASixtyPairMlc) {
  test::PlanSpec spec;
  test::PlanBeam arc;
  arc.number = 3;
  arc.name = "Arc CW";
  arc.type = "DYNAMIC";
  arc.devices = {{"ASYMX", 1, ""}, {"ASYMY", 1, ""}, {"MLCX", 60, millennium_boundaries()}};
  auto leaves = [](int k) {
    std::string v;
    for (int bank = 0; bank < 2; ++bank)
      for (int i = 0; i < 60; ++i) {
        const double p = bank == 0 ? -30.0 + (k % 7) + (i % 3) : 25.0 - (k % 5) + (i % 4);
        v += (v.empty() ? "" : "\\") + std::to_string(p);
      }
    return v;
  };
  for (int k = 0; k < 90; ++k) {
    test::PlanControlPoint cp;
    cp.gantry = std::to_string(std::fmod(181.0 + 4.0 * k, 360.0));
    cp.weight = std::to_string(k / 89.0);
    cp.positions["MLCX"] = leaves(k);
    if (k == 0) {
      cp.collimator = "30";
      cp.couch = "0";
      cp.isocenter = "0\\10\\-5";
      cp.positions["ASYMX"] = "-50\\50";
      cp.positions["ASYMY"] = "-60\\60";
    }
    arc.control_points.push_back(cp);
  }
  spec.beams = {arc};
  auto plan = read_rt_plan(write(spec, "arc.dcm"));
  ASSERT_TRUE(plan) << plan.error();
  const Beam& b = plan->beams[0];
  EXPECT_EQ(b.type, "DYNAMIC");
  ASSERT_EQ(b.control_points.size(), 90u);
  ASSERT_TRUE(b.mlc);
  EXPECT_EQ(b.mlc->pairs(), 60u);
  EXPECT_EQ(b.mlc->boundaries_mm[10], -100.0);
  EXPECT_EQ(b.mlc->boundaries_mm[50], 100.0);
  for (int k = 0; k < 90; ++k) {
    const BeamControlPoint& cp = b.control_points[k];
    EXPECT_NEAR(cp.gantry_deg, std::fmod(181.0 + 4.0 * k, 360.0), 1e-6);
    EXPECT_EQ(cp.collimator_deg, 30.0);  // inherited from the first control point
    EXPECT_EQ(cp.isocenter_mm, glm::dvec3(0, 10, -5));
    EXPECT_EQ(cp.x1_mm, -50.0);
    EXPECT_EQ(cp.y2_mm, 60.0);
    ASSERT_EQ(cp.leaves_mm.size(), 120u);
    EXPECT_NEAR(cp.leaves_mm[0], -30.0 + (k % 7), 1e-6);
    EXPECT_NEAR(cp.leaves_mm[60 + 3], 25.0 - (k % 5) + 3, 1e-6);
    EXPECT_NEAR(cp.cumulative_meterset_weight, k / 89.0, 1e-6);
  }
  // rvx plan --json lists every control point with its numbers.
  const auto j = nlohmann::json::parse(rt_plan_json(plan.value()));
  ASSERT_EQ(j["beams"].size(), 1u);
  EXPECT_EQ(j["beams"][0]["control_points"].size(), 90u);
  EXPECT_EQ(j["beams"][0]["mlc"]["leaf_pairs"], 60);
  EXPECT_NEAR(j["beams"][0]["control_points"][89]["gantry_deg"].get<double>(), std::fmod(181.0 + 4 * 89, 360.0), 1e-6);
  EXPECT_EQ(j["beams"][0]["control_points"][0]["leaves_bank2_mm"].size(), 60u);
  const std::string text = rt_plan_text(plan.value());
  EXPECT_NE(text.find("beam 3 'Arc CW': DYNAMIC PHOTON"), std::string::npos) << text;
  EXPECT_NE(text.find("cp 89: gantry"), std::string::npos);
}

TEST(RtPlanRead, PatientPositionFromTheCtWhenThePlanHasNone) {
  test::PlanSpec spec;
  spec.setups.clear();
  auto beam = test::jaw_plan_beam(1, "A", 0, 0, 0, "0\\0\\0", "-10\\10\\-10\\10");
  beam.setup.reset();
  spec.beams = {beam};
  const std::string path = write(spec, "no_setup.dcm");
  auto from_ct = read_rt_plan(path, "FFP");
  ASSERT_TRUE(from_ct) << from_ct.error();
  EXPECT_EQ(from_ct->beams[0].patient_position, PatientPosition::ffp);
  EXPECT_TRUE(from_ct->notes.empty());
  auto assumed = read_rt_plan(path);
  ASSERT_TRUE(assumed);
  EXPECT_EQ(assumed->beams[0].patient_position, PatientPosition::hfs);
  ASSERT_EQ(assumed->notes.size(), 1u);
  EXPECT_NE(assumed->notes[0].find("HFS assumed"), std::string::npos);
  auto unknown_ct = read_rt_plan(path, "SITTING");
  ASSERT_FALSE(unknown_ct);
  EXPECT_NE(unknown_ct.error().find("'SITTING'"), std::string::npos);
}

// Each bad plan: refused, with the file, the beam and the attribute in one line.
TEST(RtPlanRead, BadValuesAreRefusedByName) {
  struct Case {
    const char* name;
    std::function<void(test::PlanSpec&)> edit;
    const char* expected;
  };
  const Case cases[] = {
      {"sad_zero", [](test::PlanSpec& s) { s.beams[0].sad = "0"; }, "SAD"},
      {"sad_negative", [](test::PlanSpec& s) { s.beams[0].sad = "-1000"; }, "SAD"},
      {"sad_text", [](test::PlanSpec& s) { s.beams[0].sad = "far"; }, "SourceAxisDistance 'far' is not a number"},
      {"x1_past_x2", [](test::PlanSpec& s) { s.beams[0].control_points[0].positions["ASYMX"] = "30\\-30"; },
       "X1 (30 mm) lies past X2"},
      {"nan_gantry", [](test::PlanSpec& s) { s.beams[0].control_points[0].gantry = "NaN"; }, "gantry angle"},
      {"nan_couch_later", [](test::PlanSpec& s) { s.beams[0].control_points[1].couch = "nan"; }, "control point 1"},
      {"no_gantry", [](test::PlanSpec& s) { s.beams[0].control_points[0].gantry.reset(); }, "no GantryAngle"},
      {"no_iso", [](test::PlanSpec& s) { s.beams[0].control_points[0].isocenter.reset(); }, "no IsocenterPosition"},
      {"iso_two_values", [](test::PlanSpec& s) { s.beams[0].control_points[0].isocenter = "1\\2"; }, "not 3"},
      {"no_jaw_positions", [](test::PlanSpec& s) { s.beams[0].control_points[0].positions.erase("ASYMY"); },
       "no LeafJawPositions for ASYMY"},
      {"no_devices", [](test::PlanSpec& s) { s.beams[0].devices.clear(); }, "BeamLimitingDeviceSequence"},
      {"no_control_points", [](test::PlanSpec& s) { s.beams[0].control_points.clear(); }, "ControlPointSequence"},
      {"count_mismatch", [](test::PlanSpec& s) { s.beams[0].declared_control_points = 5; }, "NumberOfControlPoints is 5"},
      {"no_beams", [](test::PlanSpec& s) { s.beams.clear(); }, "BeamSequence"},
      {"no_beam_sequence", [](test::PlanSpec& s) { s.write_beam_sequence = false; }, "BeamSequence"},
      {"unknown_position", [](test::PlanSpec& s) { s.setups[1] = "SITTING"; }, "'SITTING'"},
      {"bad_type", [](test::PlanSpec& s) { s.beams[0].type = "ARC"; }, "BeamType 'ARC'"},
      {"mlc_outside", [](test::PlanSpec& s) {
         s.beams[0].devices.push_back({"MLCX", 2, "-10\\0\\10"});
         s.beams[0].control_points[0].positions["MLCX"] = "-5\\-5\\5\\80000";
       }, "leaf 2 of bank 2"},
      {"mlc_behind_jaws", [](test::PlanSpec& s) {
         s.beams[0].devices.push_back({"MLCX", 2, "-10\\0\\10"});
         s.beams[0].control_points[0].positions["MLCX"] = "60\\60\\70\\70";
       }, "the field is closed"},
      {"mlc_count", [](test::PlanSpec& s) {
         s.beams[0].devices.push_back({"MLCX", 2, "-10\\0\\10"});
         s.beams[0].control_points[0].positions["MLCX"] = "-5\\5";
       }, "MLCX has 2 LeafJawPositions"},
      {"boundaries", [](test::PlanSpec& s) { s.beams[0].devices.push_back({"MLCX", 2, "-10\\10"}); },
       "2 LeafPositionBoundaries for 2 leaf pairs"},
      {"two_mlcs", [](test::PlanSpec& s) {
         s.beams[0].devices.push_back({"MLCX", 1, "-10\\10"});
         s.beams[0].devices.push_back({"MLCY", 1, "-10\\10"});
       }, "two beam limiting devices"},
      {"unknown_device", [](test::PlanSpec& s) { s.beams[0].control_points[0].positions["MLCY"] = "0\\0"; },
       "does not list"},
      {"duplicate_numbers", [](test::PlanSpec& s) { s.beams.push_back(s.beams[0]); }, "two beams have BeamNumber 4"},
      {"ion_plan", [](test::PlanSpec& s) { s.sop_class = "1.2.840.10008.5.1.4.1.1.481.8"; }, "RT Ion Plan"},
  };
  for (const Case& c : cases) {
    test::PlanSpec spec;
    spec.beams = {test::jaw_plan_beam(4, "Lat", 90, 0, 0, "0\\0\\0", "-50\\50\\-50\\50")};
    c.edit(spec);
    const std::string path = write(spec, std::string(c.name) + ".dcm");
    auto plan = read_rt_plan(path);
    ASSERT_FALSE(plan) << c.name;
    EXPECT_NE(plan.error().find(path), std::string::npos) << c.name << ": " << plan.error();
    EXPECT_NE(plan.error().find(c.expected), std::string::npos) << c.name << ": " << plan.error();
    EXPECT_EQ(plan.error().find('\n'), std::string::npos) << c.name;
  }
}

}  // namespace
}  // namespace rvx
