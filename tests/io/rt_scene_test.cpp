// Scenes with radiotherapy: a generated CT series with a plan and a structure set in its frame of
// reference, manual beams, target spheres, and the refusals (another frame of reference, an
// isocentre kilometres away, a beam that misses, structures without a volume).
#include <gtest/gtest.h>

#include <filesystem>

#include "dicom_test_writer.h"
#include "io/scene_loader.h"
#include "rt_test_writer.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;
const std::string kFrame = "1.2.826.0.1.3680043.9.7777.9";

// 40 x 40 x 20 voxels of 5 mm: the box x, y in [-100, 100], z in [-50, 50] mm.
std::string ct_series(const std::string& name, const std::string& position = "HFS") {
  const fs::path dir = fs::temp_directory_path() / "rvx_rt_scene_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int k = 0; k < 20; ++k) {
    test::SliceSpec s;
    s.rows = s.columns = 40;
    s.row_spacing = s.column_spacing = 5.0;
    s.position = {-97.5, -97.5, -47.5 + 5.0 * k};
    s.instance_number = k + 1;
    s.patient_position = position;
    s.pixels.assign(40 * 40, 0);
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) s.pixels[j * 40 + i] = (i - 20) * (i - 20) + (j - 20) * (j - 20) < 300 ? 40 : -1000;
    test::write_dicom((dir / ("ct" + std::to_string(k) + ".dcm")).string(), s);
  }
  return dir.string();
}

std::string plan_file(const std::string& name, const test::PlanSpec& spec) {
  const fs::path path = fs::temp_directory_path() / "rvx_rt_scene_test" / (name + ".dcm");
  fs::create_directories(path.parent_path());
  test::write_rt_plan(path.string(), spec);
  return path.string();
}

test::PlanSpec two_beam_plan(const std::string& iso = "0\\0\\0") {
  test::PlanSpec spec;
  spec.frame_of_reference_uid = kFrame;
  spec.setups.clear();  // the CT says where the patient lies
  spec.beams = {test::jaw_plan_beam(1, "AP", 0, 0, 0, iso, "-30\\30\\-20\\20"),
                test::jaw_plan_beam(2, "LAT", 90, 0, 0, iso, "-25\\25\\-25\\25")};
  for (auto& b : spec.beams) b.setup.reset();
  return spec;
}

TEST(RtScene, PlanStructuresAndSphereOnTheCt) {
  SceneRequest r;
  r.volume_path = ct_series("ct");
  r.radiotherapy.rtplan_path = plan_file("two_beams", two_beam_plan());
  BeamStyle tint;
  tint.tint_strength = 0.5f;
  r.radiotherapy.beam_styles.push_back({"", tint});
  test::StructSpec structures;
  test::StructRoi ptv;
  ptv.name = "PTV";
  ptv.interpreted_type = "PTV";
  for (double z : {-5.0, 0.0, 5.0}) ptv.contours.push_back({"CLOSED_PLANAR", {-12.5, -12.5, z, 12.5, -12.5, z, 12.5, 12.5, z, -12.5, 12.5, z}});
  structures.rois = {ptv};
  const fs::path rs = fs::temp_directory_path() / "rvx_rt_scene_test" / "rs.dcm";
  test::write_rt_struct(rs.string(), structures);
  r.radiotherapy.rtstruct_path = rs.string();
  r.radiotherapy.spheres.push_back({{0, 0, 0}, 15.0, std::nullopt, std::nullopt});
  auto scene = load_scene(r);
  ASSERT_TRUE(scene) << scene.error();
  ASSERT_EQ(scene->beams.size(), 2u);
  EXPECT_EQ(scene->beams[0].patient_position, PatientPosition::hfs);  // from the CT
  EXPECT_EQ(scene->beams[1].tint_strength, 0.5f);
  EXPECT_EQ(scene->beams[1].plan_label, "TestPlan");
  int beam_meshes = 0, spheres = 0;
  for (const auto& m : scene->meshes) {
    if (m.beam >= 0) {
      ++beam_meshes;
      EXPECT_EQ(m.triangles.size(), 12u);
      EXPECT_EQ(open_edge_count(m), 0u);
      // Cut to the CT: between the depths of its nearest and farthest faces (both beams are
      // normal to a face of the box: 100 mm either side of the isocentre).
      const BeamFrame f = beam_frame(scene->beams[m.beam], scene->beams[m.beam].control_points[0]);
      for (const auto& v : m.vertices) {
        EXPECT_LE(glm::dot(glm::dvec3(v) - f.source_mm, f.axis), 1100.01);
        EXPECT_GE(glm::dot(glm::dvec3(v) - f.source_mm, f.axis), 899.99);
      }
    } else {
      ++spheres;
    }
  }
  EXPECT_EQ(beam_meshes, 2);
  EXPECT_EQ(spheres, 1);
  // The PTV (±12.5 mm): 5 x 5 voxel centres (-12.5 .. 7.5 mm: left edge in, right edge out) on
  // the slices within 2.5 mm of the planes -5, 0, 5: z = -7.5, -2.5, 2.5, 7.5.
  ASSERT_TRUE(scene->labels);
  EXPECT_EQ(std::count(scene->labels->labels.begin(), scene->labels->labels.end(), Label(1)), 4 * 25);
}

TEST(RtScene, ManualBeamsTakeTheirOwnStyleOverTheScenes) {
  SceneRequest r;
  r.volume_path = ct_series("manual");
  ManualBeam m;
  m.beam.name = "oblique";
  m.beam.number = 1;
  BeamControlPoint cp;
  cp.gantry_deg = 45;
  cp.collimator_deg = 10;
  m.beam.control_points = {cp};
  m.style.color = glm::vec3(1, 0, 1);
  r.radiotherapy.beams = {m};
  BeamStyle all;
  all.color = glm::vec3(0, 0, 1);
  all.surface = false;
  r.radiotherapy.beam_styles.push_back({"", all});
  auto scene = load_scene(r);
  ASSERT_TRUE(scene) << scene.error();
  ASSERT_EQ(scene->beams.size(), 1u);
  EXPECT_EQ(scene->beams[0].color, glm::vec3(1, 0, 1));
  EXPECT_FALSE(scene->beams[0].show_surface);
  ASSERT_EQ(scene->meshes.size(), 1u);
  EXPECT_EQ(scene->meshes[0].rgba.a, 0.f);  // no surface, still there for the highlighting
}

TEST(RtScene, RefusalsNameTheFileAndTheProblem) {
  const std::string ct = ct_series("refusals");
  auto error_of = [&](auto edit) {
    SceneRequest r;
    r.volume_path = ct;
    edit(r);
    auto scene = load_scene(r);
    return scene ? std::string() : scene.error();
  };
  auto other_frame = two_beam_plan();
  other_frame.frame_of_reference_uid = "1.2.3.4.5";
  const std::string plan_other = plan_file("other_frame", other_frame);
  std::string e = error_of([&](SceneRequest& r) { r.radiotherapy.rtplan_path = plan_other; });
  EXPECT_NE(e.find(plan_other), std::string::npos) << e;
  EXPECT_NE(e.find("frame of reference 1.2.3.4.5"), std::string::npos) << e;

  const std::string far = plan_file("far", two_beam_plan("5000000\\0\\0"));
  e = error_of([&](SceneRequest& r) { r.radiotherapy.rtplan_path = far; });
  EXPECT_NE(e.find(far), std::string::npos) << e;
  EXPECT_NE(e.find("outside the volume"), std::string::npos) << e;

  // The structure set in another frame of reference, and one of its ROIs in another.
  test::StructSpec rs;
  rs.frame_of_reference_uid = "9.9.9";
  test::StructRoi roi;
  roi.name = "GTV";
  roi.contours.push_back({"CLOSED_PLANAR", {0, 0, 0, 10, 0, 0, 10, 10, 0}});
  rs.rois = {roi};
  const fs::path rs_path = fs::temp_directory_path() / "rvx_rt_scene_test" / "rs_other.dcm";
  test::write_rt_struct(rs_path.string(), rs);
  e = error_of([&](SceneRequest& r) { r.radiotherapy.rtstruct_path = rs_path.string(); });
  EXPECT_NE(e.find(rs_path.string()), std::string::npos) << e;
  EXPECT_NE(e.find("the structure set is in frame of reference 9.9.9"), std::string::npos) << e;
  rs.frame_of_reference_uid = kFrame;
  rs.rois[0].frame_of_reference_uid = "9.9.8";
  const fs::path roi_path = fs::temp_directory_path() / "rvx_rt_scene_test" / "roi_other.dcm";
  test::write_rt_struct(roi_path.string(), rs);
  e = error_of([&](SceneRequest& r) { r.radiotherapy.rtstruct_path = roi_path.string(); });
  EXPECT_NE(e.find("ROI 'GTV' is in frame of reference 9.9.8"), std::string::npos) << e;

  SceneRequest no_volume;
  no_volume.radiotherapy.rtstruct_path = rs_path.string();
  auto s = load_scene(no_volume);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("there is none (volume_path)"), std::string::npos) << s.error();
  EXPECT_EQ(s.error_value().field, "rtstruct_path");

  e = error_of([&](SceneRequest& r) {
    ManualBeam m;
    m.beam.name = "bad";
    BeamControlPoint cp;
    cp.x1_mm = 40;
    cp.x2_mm = -40;
    m.beam.control_points = {cp};
    r.radiotherapy.beams = {m};
  });
  EXPECT_NE(e.find("beam 0 'bad': jaw X1 (40 mm) lies past X2"), std::string::npos) << e;
  e = error_of([&](SceneRequest& r) { r.radiotherapy.spheres.push_back({{0, 0, 0}, -3.0, std::nullopt, std::nullopt}); });
  EXPECT_NE(e.find("sphere 1: radius"), std::string::npos) << e;
}

TEST(RtScene, BeamsWithoutAVolumeSpanTheirIsocentre) {
  SceneRequest r;
  r.radiotherapy.rtplan_path = RVX_TESTDATA_DIR "/rt/24mm_x_20mm_rectangle.dcm";
  auto scene = load_scene(r);
  ASSERT_TRUE(scene) << scene.error();
  ASSERT_EQ(scene->meshes.size(), 1u);
  // The MLC rectangle: one piece, 12 faces, spanning 150 mm either side of the isocentre.
  EXPECT_EQ(scene->meshes[0].triangles.size(), 12u);
  const SceneBox box = beam_bounds(*scene);
  EXPECT_EQ(box.lo, glm::dvec3(-150));
  EXPECT_EQ(box.hi, glm::dvec3(150));
}

}  // namespace
}  // namespace rvx
