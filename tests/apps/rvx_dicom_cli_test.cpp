// rvx series / info / convert and render --volume DIR --series on generated DICOM series.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "dicom_test_writer.h"
#include "rvx_run.h"
#include "test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace rvx::test;

namespace {

const std::string kCt = "1.2.826.0.1.3680043.9.8888.1";
const std::string kMr = "1.2.826.0.1.3680043.9.8888.2";

// A folder with a 5x6x4 CT series (HU = test_pixel - 1024), a 3-slice MR series with a gap
// (so it cannot load), and a stray text file.
class DicomCli : public testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "ct");
    fs::create_directories(dir_ / "mr");
    for (int s = 0; s < 4; ++s) {
      SliceSpec p;
      p.series_uid = kCt;
      p.description = "head ct";
      p.instance_number = s + 1;
      p.position = {-10.0, 20.0, 30.0 + 2.5 * s};
      p.intercept = -1024;
      for (int j = 0; j < p.rows; ++j)
        for (int i = 0; i < p.columns; ++i) {
          p.pixels.push_back(test_pixel(i, j, s));
          lo_ = std::min(lo_, test_pixel(i, j, s) - 1024);
          hi_ = std::max(hi_, test_pixel(i, j, s) - 1024);
        }
      write_dicom((dir_ / "ct" / ("ct" + std::to_string(s) + ".dcm")).string(), p);
    }
    for (int s : {0, 1, 3}) {
      SliceSpec p;
      p.series_uid = kMr;
      p.modality = "MR";
      p.series_number = 2;
      p.instance_number = s + 1;
      p.position = {0.0, 0.0, 1.0 * s};
      p.pixels.assign(std::size_t(p.rows * p.columns), 100 + s);
      write_dicom((dir_ / "mr" / ("mr" + std::to_string(s))).string(), p);  // no extension
    }
    std::ofstream(dir_ / "notes.txt") << "exported by a workstation\n";
  }
  std::string dir() const { return scratch_.str(); }
  rvx::test::ScratchDir scratch_{"rvx_dicom_cli"};
  const fs::path& dir_ = scratch_.path();
  int lo_ = 1 << 30, hi_ = -(1 << 30);
};

}  // namespace

TEST_F(DicomCli, SeriesJsonListsBothSeriesAndTheProblems) {
  const RvxRun r = run_rvx("series " + dir() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["series"].size(), 2u);
  const json& ct = j["series"][0];
  EXPECT_EQ(ct["id"], kCt);
  EXPECT_EQ(ct["modality"], "CT");
  EXPECT_EQ(ct["description"], "head ct");
  EXPECT_EQ(ct["files"], 4);
  EXPECT_EQ(ct["dims"], json({5, 6, 4}));
  EXPECT_NEAR(ct["spacing_mm"][2].get<double>(), 2.5, 1e-6);
  EXPECT_EQ(ct["loadable"], true);
  const json& mr = j["series"][1];
  EXPECT_EQ(mr["id"], kMr);
  EXPECT_EQ(mr["loadable"], false);
  EXPECT_NE(mr["problem"].get<std::string>().find("missing slices: 1 slice(s) missing"), std::string::npos);
  ASSERT_EQ(j["skipped"].size(), 1u);
  EXPECT_EQ(j["skipped"][0]["reason"], "not a DICOM file");
}

TEST_F(DicomCli, SeriesTextSaysWhatCannotLoad) {
  const RvxRun r = run_rvx("series " + dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(dir() + ": 2 series, 1 file(s) skipped"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cannot load: missing slices"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("5x6x4"), std::string::npos) << r.out;
}

TEST_F(DicomCli, InfoJsonOfTheCtSeries) {
  const RvxRun r = run_rvx("info " + dir() + " --series " + kCt + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["dims"], json({5, 6, 4}));
  EXPECT_NEAR(j["spacing_mm"][0].get<double>(), 0.6, 1e-9);  // PixelSpacing[1]: between columns
  EXPECT_NEAR(j["spacing_mm"][1].get<double>(), 0.8, 1e-9);  // PixelSpacing[0]: between rows
  EXPECT_NEAR(j["spacing_mm"][2].get<double>(), 2.5, 1e-9);
  EXPECT_EQ(j["origin_mm"], json({-10.0, 20.0, 30.0}));
  EXPECT_EQ(j["direction"], json({{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}));
  EXPECT_EQ(j["datatype"], "int16");
  EXPECT_EQ(j["min"], double(lo_));
  EXPECT_EQ(j["max"], double(hi_));
  EXPECT_EQ(j["modality"], "CT");
  EXPECT_EQ(j["series_uid"], kCt);
}

TEST_F(DicomCli, InfoWithoutSeriesChoiceFailsWithOneLine) {
  const RvxRun r = run_rvx("info " + dir() + " --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("2 series; choose one with --series"), std::string::npos) << r.err;
  const RvxRun mr = run_rvx("info " + dir() + " --series " + kMr);
  EXPECT_EQ(mr.exit_code, 1);
  EXPECT_NE(mr.err.find("missing slices"), std::string::npos) << mr.err;
}

TEST_F(DicomCli, ConvertWritesNiftiThatReadsBackTheSame) {
  const std::string out = (dir_ / "ct.nii.gz").string();
  const RvxRun c = run_rvx("convert " + dir() + " --series " + kCt + " " + out);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  ASSERT_TRUE(fs::exists(out));
  const json a = json::parse(run_rvx("info " + dir() + " --series " + kCt + " --json").out);
  const RvxRun r = run_rvx("info " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json b = json::parse(r.out);
  EXPECT_EQ(b["dims"], a["dims"]);
  EXPECT_EQ(b["datatype"], "int16");
  EXPECT_EQ(b["min"], a["min"]);
  EXPECT_EQ(b["max"], a["max"]);
  for (int c3 = 0; c3 < 3; ++c3) {
    EXPECT_NEAR(b["spacing_mm"][c3].get<double>(), a["spacing_mm"][c3].get<double>(), 1e-5);
    EXPECT_NEAR(b["origin_mm"][c3].get<double>(), a["origin_mm"][c3].get<double>(), 1e-4);
    for (int r3 = 0; r3 < 3; ++r3)
      EXPECT_NEAR(b["direction"][c3][r3].get<double>(), a["direction"][c3][r3].get<double>(), 1e-6);
  }
}

TEST_F(DicomCli, ConvertRefusesBadOutputAndWritesNothing) {
  const RvxRun r = run_rvx("convert " + dir() + " --series " + kCt + " " + (dir_ / "ct.png").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("output must end in .nii"), std::string::npos);
  const RvxRun bad = run_rvx("convert " + dir() + " --series " + kMr + " " + (dir_ / "mr.nii.gz").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_FALSE(fs::exists(dir_ / "mr.nii.gz"));
}

TEST_F(DicomCli, ConvertRefusesAMissingOutputFolderBeforeLoading) {
  const std::string out = (dir_ / "no_such_folder" / "ct.nii.gz").string();
  const RvxRun r = run_rvx("convert " + dir() + " --series " + kCt + " " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("output folder '" + (dir_ / "no_such_folder").string() + "' does not exist"),
            std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "no_such_folder"));
}

TEST_F(DicomCli, RenderLoadsADicomSeries) {
  const std::string png = (dir_ / "ct.png").string();
  const RvxRun r = run_rvx("render --volume " + dir() + " --series " + kCt + " --size 24x16 -o " + png);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(png));
  const RvxRun bad = run_rvx("render --volume " + dir() + " --size 24x16 -o " + (dir_ / "two.png").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_FALSE(fs::exists(dir_ / "two.png"));
}

TEST_F(DicomCli, RenderRejectsABadMeshTransform) {
  const std::string off = (dir_ / "tri.off").string();
  std::ofstream(off) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string png = (dir_ / "mesh.png").string();
  const RvxRun r = run_rvx("render --mesh " + off + " --mesh-transform \"t=1,2\" -o " + png);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'t=' needs three numbers"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
  const RvxRun ok = run_rvx("render --mesh " + off + " --mesh-transform \"t=10,0,0;r=0,0,45;s=20\" --size 16x16 -o " + png);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  const RvxRun early = run_rvx("render --mesh-transform \"s=2\" -o " + png);
  EXPECT_NE(early.err.find("--mesh-transform: must follow a --mesh"), std::string::npos);
}
