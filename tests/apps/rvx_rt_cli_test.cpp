// rvx with radiotherapy files, as a user runs it: `rvx plan`, `rvx render --volume CT --rtplan
// PLAN --rtstruct RS` end to end on a generated CT series, and bad input (one line naming the
// option or file, exit != 0, no output file).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dicom_test_writer.h"
#include "rt_test_writer.h"
#include "rvx_run.h"

namespace {

namespace fs = std::filesystem;
const std::string kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";
const std::string kFrame = "1.2.826.0.1.3680043.9.7777.9";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class RvxRt : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("rvx_rt_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "ct");
    // 32 x 32 x 16 voxels of 6 mm centred on the origin: water cylinder in air.
    for (int k = 0; k < 16; ++k) {
      rvx::test::SliceSpec s;
      s.rows = s.columns = 32;
      s.row_spacing = s.column_spacing = 6.0;
      s.position = {-93.0, -93.0, -45.0 + 6.0 * k};
      s.instance_number = k + 1;
      s.patient_position = "HFS";
      s.pixels.assign(32 * 32, -1000);
      for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i)
          if ((i - 15.5) * (i - 15.5) + (j - 15.5) * (j - 15.5) < 144) s.pixels[j * 32 + i] = 0;
      rvx::test::write_dicom((dir_ / "ct" / ("ct" + std::to_string(k) + ".dcm")).string(), s);
    }
    plan_ = plan("plan.dcm", kFrame, "0\\0\\0");
    rvx::test::StructSpec rs;
    rvx::test::StructRoi ptv;
    ptv.name = "PTV";
    ptv.interpreted_type = "PTV";
    for (double z = -9; z <= 9; z += 6)
      ptv.contours.push_back({"CLOSED_PLANAR", {-15, -15, z, 15, -15, z, 15, 15, z, -15, 15, z}});
    rs.rois = {ptv};
    rtstruct_ = (dir_ / "rs.dcm").string();
    rvx::test::write_rt_struct(rtstruct_, rs);
    output_ = (dir_ / "out.png").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string plan(const std::string& name, const std::string& frame, const std::string& iso) {
    rvx::test::PlanSpec spec;
    spec.frame_of_reference_uid = frame;
    spec.beams = {rvx::test::jaw_plan_beam(1, "AP", 0, 0, 0, iso, "-30\\30\\-20\\20"),
                  rvx::test::jaw_plan_beam(2, "LAT", 90, 0, 0, iso, "-25\\25\\-25\\25")};
    const std::string path = (dir_ / name).string();
    rvx::test::write_rt_plan(path, spec);
    return path;
  }

  rvx::test::RvxRun run(const std::string& args) { return rvx::test::run_rvx(args); }

  void expect_clean_failure(const std::string& args, const std::string& needle) {
    fs::remove(output_);
    const rvx::test::RvxRun r = run("render --size 48x48 " + args + " -o " + output_);
    EXPECT_FALSE(r.crashed) << args;
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
    EXPECT_FALSE(fs::exists(output_)) << args;
  }

  std::string ct() const { return (dir_ / "ct").string(); }

  fs::path dir_;
  std::string plan_, rtstruct_, output_;
};

TEST_F(RvxRt, PlanListsTheBeams) {
  const rvx::test::RvxRun r = run("plan " RVX_TESTDATA_DIR "/rt/FFF_example.dcm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("plan label: ARectangle6FFF"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("treatment machine: 2619"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("beam 1 'AP': STATIC PHOTON, SAD 1000 mm, HFS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("MLCX 80 leaf pairs"), std::string::npos) << r.out;
  const rvx::test::RvxRun j = run("plan --json " + plan_);
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  ASSERT_EQ(doc["beams"].size(), 2u);
  EXPECT_EQ(doc["beams"][1]["name"], "LAT");
  EXPECT_EQ(doc["beams"][1]["control_points"][0]["gantry_deg"], 90.0);
  EXPECT_EQ(doc["beams"][0]["control_points"][0]["jaws_mm"]["x1"], -30.0);
  EXPECT_EQ(doc["frame_of_reference_uid"], kFrame);
  const rvx::test::RvxRun bad = run("plan " + kPydicom + "/rtplan_truncated.dcm");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("rtplan_truncated.dcm"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1);
  EXPECT_NE(run("plan").exit_code, 0);
}

TEST_F(RvxRt, RenderCtWithPlanAndStructureSet) {
  const std::string stats = (dir_ / "stats.json").string();
  const rvx::test::RvxRun r = run("render --volume " + ct() + " --rtplan " + plan_ + " --rtstruct " + rtstruct_ +
                          " --sphere center=0,0,0,radius=10 --size 64x64 --stats " + stats + " -o " + output_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(output_));
  const auto s = nlohmann::json::parse(slurp(stats));
  EXPECT_EQ(s["beams"], 2);
  EXPECT_EQ(s["beam_faces"], 24);
  EXPECT_EQ(s["plan_label"], "TestPlan");
  EXPECT_EQ(s["treatment_machine"], "TestLinac");
  EXPECT_GT(s["faces"].get<int>(), 24);  // and the sphere
  // Surfaces of the structures, a filtered plan, an arc flag on static beams (no change).
  const rvx::test::RvxRun r2 = run("render --volume " + ct() + " --rtplan " + plan_ + " --beam-filter lat --arc --rtstruct " +
                           rtstruct_ + " --rtstruct-surfaces --roi PTV --beam-style LAT:color=#ff00ff,tint=0.6 "
                           "--size 64x64 --stats " + stats + " -o " + output_);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  const auto s2 = nlohmann::json::parse(slurp(stats));
  EXPECT_EQ(s2["beams"], 1);
  EXPECT_EQ(s2["beam_faces"], 12);
  // A manual beam on the demo phantom.
  const rvx::test::RvxRun r3 = run("render --beam gantry=45,collimator=0,couch=0,iso=18,10,28,jaws=-15,15,-15,15,name=oblique "
                           "--size 48x48 -o " + output_);
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
}

TEST_F(RvxRt, BadInputIsOneLineAndNoImage) {
  const std::string base = "--volume " + ct() + " ";
  expect_clean_failure(base + "--beam gantry=nan,iso=0,0,0,jaws=-5,5,-5,5", "--beam: gantry: expected a number, got 'nan'");
  expect_clean_failure(base + "--beam gantry=0,iso=0,0,0,jaws=40,-40,-5,5", "--beam: beam 1 'beam 1': jaw X1 (40 mm) lies past X2");
  expect_clean_failure(base + "--beam gantry=0,iso=0,0,0,jaws=-5,5,-5,5,sad=-5", "SAD");
  expect_clean_failure(base + "--beam gantry=0,iso=0,0,0", "--beam: jaws: required");
  expect_clean_failure(base + "--beam gantry=0,iso=0,0,jaws=-5,5,-5,5", "--beam: iso: expected 3 numbers");
  expect_clean_failure(base + "--beam gantry=0,iso=0,0,0,jaws=-5,5,-5,5,energy=6", "--beam: energy: unknown key");
  expect_clean_failure(base + "--beam gantry=0,iso=5000000,0,0,jaws=-5,5,-5,5", "outside the volume");
  expect_clean_failure(base + "--rtplan " + plan("far.dcm", kFrame, "0\\-4000000\\0"), "outside the volume");
  expect_clean_failure(base + "--rtplan " + plan("other.dcm", "1.2.3", "0\\0\\0"), "frame of reference 1.2.3");
  expect_clean_failure(base + "--rtplan " + kPydicom + "/rtplan_truncated.dcm", "--rtplan: ");
  expect_clean_failure(base + "--rtplan " + kPydicom + "/rtstruct.dcm", "RT Structure Set");
  expect_clean_failure(base + "--rtplan " + plan_ + " --beam-filter Vertex", "--beam-filter: ");
  expect_clean_failure(base + "--rtplan " + plan_ + " --beam-style Vertex:tint=0.2", "--beam-style: no beam 'Vertex'");
  expect_clean_failure(base + "--beam-style tint=2", "--beam-style: tint: expected a value in 0..1");
  expect_clean_failure(base + "--rtstruct " + kPydicom + "/rtstruct.dcm", "frame of reference");
  expect_clean_failure(base + "--rtstruct " + rtstruct_ + " --roi Brainstem", "--roi: ");
  expect_clean_failure(base + "--rtstruct " + kPydicom + "/rtplan.dcm", "is an RT Plan");
  expect_clean_failure(base + "--sphere center=0,0,0,radius=0", "--sphere: sphere 1: radius");
  expect_clean_failure(base + "--sphere center=0,0,radius=3", "--sphere: center: expected 3 numbers");
}

}  // namespace
