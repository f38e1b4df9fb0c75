// RT Structure Set import: pydicom's rtstruct.dcm (a body box on three planes, two isocentre
// points) and structure sets written here with DCMTK, good and bad.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/rt_struct.h"
#include "rt_test_writer.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;
const std::string kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rvx_rt_struct_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

TEST(RtStructRead, PydicomStructureSet) {
  const std::string path = kPydicom + "/rtstruct.dcm";
  auto set = read_rt_struct(path);
  ASSERT_TRUE(set) << set.error();
  EXPECT_EQ(set->label, "sep30");
  EXPECT_EQ(set->frame_of_reference_uid, "1.2.826.0.1.3680043.8.498.2010020400001.2");
  ASSERT_EQ(set->rois.size(), 3u);
  const Roi& body = set->rois[0];
  EXPECT_EQ(body.number, 1);
  EXPECT_EQ(body.name, "patient");
  EXPECT_EQ(body.interpreted_type, "EXTERNAL");
  EXPECT_NEAR(body.color.r, 220 / 255.0, 1e-6);
  EXPECT_NEAR(body.color.g, 160 / 255.0, 1e-6);
  EXPECT_NEAR(body.color.b, 120 / 255.0, 1e-6);
  ASSERT_EQ(body.contours.size(), 3u);
  EXPECT_EQ(body.contours[1].size(), 6u);
  EXPECT_EQ(body.contours[2][0], glm::dvec3(200, 0, -180));
  EXPECT_EQ(set->rois[1].name, "Isocenter 1");
  EXPECT_EQ(set->rois[1].interpreted_type, "ISOCENTER");
  EXPECT_TRUE(set->rois[1].contours.empty());
  EXPECT_EQ(set->rois[1].point_contours, 1u);

  // By default the body outline is not drawn and the points cannot be: nothing is left.
  auto none = select_rois(*set, "", path);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().find("besides the body outline"), std::string::npos) << none.error();
  auto points = select_rois(*set, "isocenter 1", path);
  ASSERT_FALSE(points);
  EXPECT_NE(points.error().find("only points"), std::string::npos) << points.error();
  auto body_only = select_rois(*set, "PATIENT", path);
  ASSERT_TRUE(body_only) << body_only.error();
  ASSERT_EQ(body_only->size(), 1u);

  // On a 2 mm grid with centres at odd mm: the box x -200..200, y -150..150 holds 200 x 150
  // centres per slice; planes 10 mm apart on 1 mm slices reach 5 mm: z -205..-175, 31 slices.
  VolumeGeometry g;
  g.dims = {210, 160, 33};
  g.spacing_mm = {2, 2, 1};
  g.origin_mm = {-209, -159, -206};
  auto lv = rasterize_rois(*body_only, g);
  ASSERT_TRUE(lv) << lv.error();
  EXPECT_EQ(std::size_t(std::count(lv->labels.begin(), lv->labels.end(), Label(1))), 31u * 200u * 150u);
}

test::StructSpec two_rois() {
  test::StructSpec spec;
  test::StructRoi ptv;
  ptv.number = 7;
  ptv.name = "PTV_60";
  ptv.color = "255\\0\\0";
  ptv.interpreted_type = "PTV";
  for (double z = -6; z <= 6; z += 2) {
    test::StructContour c;
    const double r = std::sqrt(100.0 - z * z);
    for (int a = 0; a < 24; ++a)
      for (double v : {r * std::cos(a * M_PI / 12), r * std::sin(a * M_PI / 12), z}) c.points.push_back(v);
    ptv.contours.push_back(c);
  }
  test::StructRoi cord;
  cord.number = 3;
  cord.name = "SpinalCord";
  cord.color = "";
  cord.interpreted_type = "ORGAN";
  test::StructContour c;
  c.points = {-5, 20, 0, 5, 20, 0, 5, 30, 0, -5, 30, 0};
  cord.contours.push_back(c);
  test::StructRoi body;
  body.number = 1;
  body.name = "BODY";
  body.interpreted_type = "EXTERNAL";
  c.points = {-90, -90, 0, 90, -90, 0, 90, 90, 0, -90, 90, 0};
  body.contours.push_back(c);
  spec.rois = {ptv, cord, body};
  return spec;
}

TEST(RtStructRead, WrittenStructureSetWithTargetOrganAndBody) {
  const std::string path = temp_path("three.dcm");
  test::write_rt_struct(path, two_rois());
  auto set = read_rt_struct(path);
  ASSERT_TRUE(set) << set.error();
  ASSERT_EQ(set->rois.size(), 3u);
  EXPECT_EQ(set->rois[0].number, 7);
  EXPECT_TRUE(set->rois[0].is_target());
  EXPECT_EQ(set->rois[0].contours.size(), 7u);
  EXPECT_EQ(set->rois[0].color, glm::vec3(1, 0, 0));
  EXPECT_EQ(set->rois[0].frame_of_reference_uid, "1.2.826.0.1.3680043.9.7777.9");
  // No ROIDisplayColor: a palette colour, not black.
  EXPECT_GT(set->rois[1].color.r + set->rois[1].color.g + set->rois[1].color.b, 0.5f);
  auto chosen = select_rois(*set, "", path);
  ASSERT_TRUE(chosen);
  ASSERT_EQ(chosen->size(), 2u);  // not the body
  EXPECT_EQ((*chosen)[0].name, "PTV_60");
  auto by_number = select_rois(*set, "3, body", path);
  ASSERT_TRUE(by_number);
  ASSERT_EQ(by_number->size(), 2u);
  EXPECT_EQ((*by_number)[0].name, "SpinalCord");
  auto unknown = select_rois(*set, "Parotid_L", path);
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().find("no ROI 'Parotid_L'"), std::string::npos);
  EXPECT_NE(unknown.error().find("7 'PTV_60'"), std::string::npos) << unknown.error();
}

TEST(RtStructRead, BadFilesAreRefusedByName) {
  struct Case {
    const char* name;
    std::function<void(test::StructSpec&)> edit;
    const char* expected;
  };
  const Case cases[] = {
      {"count_mismatch", [](test::StructSpec& s) { s.rois[1].contours[0].points.pop_back(); }, "ContourData holds 11 values"},
      {"two_points", [](test::StructSpec& s) { s.rois[1].contours[0].points.resize(6); }, "at least 3 points"},
      {"colour", [](test::StructSpec& s) { s.rois[0].color = "300\\0\\0"; }, "ROIDisplayColor '300\\0\\0'"},
      {"no_rois", [](test::StructSpec& s) { s.rois.clear(); }, "StructureSetROISequence"},
      {"no_contours", [](test::StructSpec& s) { s.write_roi_contours = false; }, "ROIContourSequence"},
      {"geometry_type", [](test::StructSpec& s) { s.rois[1].contours[0].type = "CIRCLE"; }, "ContourGeometricType 'CIRCLE'"},
      {"not_a_structure_set", [](test::StructSpec& s) {
         s.sop_class = "1.2.840.10008.5.1.4.1.1.481.5";
         s.modality = "RTPLAN";
       }, "is an RT Plan"},
  };
  for (const Case& c : cases) {
    test::StructSpec spec = two_rois();
    c.edit(spec);
    const std::string path = temp_path(std::string(c.name) + ".dcm");
    test::write_rt_struct(path, spec);
    auto set = read_rt_struct(path);
    ASSERT_FALSE(set) << c.name;
    EXPECT_NE(set.error().find(path), std::string::npos) << c.name << ": " << set.error();
    EXPECT_NE(set.error().find(c.expected), std::string::npos) << c.name << ": " << set.error();
  }
  auto plan = read_rt_struct(kPydicom + "/rtplan.dcm");
  ASSERT_FALSE(plan);
  EXPECT_NE(plan.error().find("is an RT Plan"), std::string::npos);
  auto dose = read_rt_struct(kPydicom + "/rtdose.dcm");
  ASSERT_FALSE(dose);
  EXPECT_NE(dose.error().find("RT Dose"), std::string::npos);
}

}  // namespace
}  // namespace rvx
