// Scene files: what is written reads back equal, paths travel with the file, and anything the
// reader does not understand refuses the whole file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "io/scene_file.h"
#include "io/scene_loader.h"
#include "test_support.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

SceneDescription full_description(const std::string& folder) {
  SceneDescription d;
  d.volume_path = folder + "/data/ct.nii.gz";
  d.series_uid = "1.2.3.4#2";
  d.classification.source = "ct-bone";
  d.classification.table = TransferFunction{{{-1000.0, {0.f, 0.f, 0.f, 0.f}}, {123.456, {0.1f, 0.2f, 0.3f, 0.0123f}}}, 1.5};
  d.classification.edited = true;
  d.labels.path = "/elsewhere/seg.nii.gz";
  LabelTable t;
  t.opacity_unit_distance_mm = 2.0;
  t.labels.push_back({1, "tumour", {1.f, 0.2f, 0.1f, 0.5f}, true, std::nullopt, false});
  t.labels.push_back({7, "rest", {0.3f, 0.3f, 0.3f, 0.1f}, false, std::nullopt, true});
  d.labels.table = t;
  SceneObject mesh;
  mesh.path = folder + "/stem.stl";
  mesh.name = "stem";
  mesh.color = glm::vec3(0.2f, 0.8f, 1.f);
  mesh.opacity = 0.5f;
  mesh.placement.translate_mm = {1.5, -2, 3};
  mesh.placement.rotate_deg = {10, 20, 30};
  mesh.placement.scale = {1, 2, 3};
  mesh.placement.base[3][0] = 7.0;  // a translation in the matrix
  SceneObject sphere;
  sphere.shape = SceneObject::Shape::sphere;
  sphere.radius_mm = 12.5;
  sphere.visible = false;
  d.objects = {mesh, sphere};
  d.camera.projection = Projection::perspective;
  d.camera.azimuth_deg = 33.3;
  d.camera.elevation_deg = -12;
  d.camera.zoom = 1.7;
  d.camera.fov_deg = 40;
  d.camera.pan_mm = {4, -5};
  d.camera.width = 640;
  d.camera.height = 480;
  d.render.method = "rects";
  d.render.intersect = "watertight";
  d.render.cells = 256;
  d.render.step_mm = 0.37;
  d.render.ert_threshold = 0.95;
  d.render.opacity_correction = false;
  d.render.empty_space_skipping = false;
  d.render.shading = true;
  d.render.refine_px = 2;
  d.render.refine_tolerance_levels = 4.5;
  d.background = {0.1f, 0.2f, 0.3f};
  return d;
}

class SceneFile : public ::testing::Test {
 protected:
  test::ScratchDir scratch_{"rvx_scene_file"};
  const std::string dir_ = scratch_.str();
  std::string write(const std::string& text) {
    const std::string path = dir_ + "/s.rvxscene";
    std::ofstream(path) << text;
    return path;
  }
  std::string error_of(const json& doc) {
    auto r = read_scene_file(write(doc.dump()));
    return r ? std::string() : r.error();
  }
};

TEST_F(SceneFile, RoundTripIsExact) {
  const SceneDescription d = full_description(dir_);
  const std::string path = dir_ + "/scene.rvxscene";
  ASSERT_TRUE(write_scene_file(path, d).ok());
  auto back = read_scene_file(path);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_TRUE(*back == d);
  // Paths inside the scene's folder are stored relative, others absolute.
  std::ifstream in(path);
  const json doc = json::parse(in);
  EXPECT_EQ(doc["volume"]["path"], "data/ct.nii.gz");
  EXPECT_EQ(doc["objects"][0]["mesh"], "stem.stl");
  EXPECT_EQ(doc["labels"]["path"], "/elsewhere/seg.nii.gz");
  EXPECT_EQ(doc["version"], kSceneFileVersion);
  EXPECT_EQ(doc["render"]["refine_px"], 2);
  EXPECT_EQ(doc["render"]["refine_tolerance_levels"], 4.5);
}

TEST_F(SceneFile, RelativePathsFollowTheFile) {
  const SceneDescription d = full_description(dir_);
  ASSERT_TRUE(write_scene_file(dir_ + "/a.rvxscene", d).ok());
  const std::string moved = dir_ + "/moved";
  fs::create_directories(moved);
  fs::rename(dir_ + "/a.rvxscene", moved + "/a.rvxscene");
  auto back = read_scene_file(moved + "/a.rvxscene");
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->volume_path, moved + "/data/ct.nii.gz");
  EXPECT_EQ(back->objects[0].path, moved + "/stem.stl");
}

TEST_F(SceneFile, UnknownKeysAndNewerVersionsAreRefused) {
  json doc = json::parse(scene_json(full_description(dir_), dir_));
  EXPECT_EQ(error_of(doc), "");
  json bad = doc;
  bad["objects"][0]["colour"] = {1, 0, 0};
  EXPECT_NE(error_of(bad).find("objects[0].colour: unknown key"), std::string::npos) << error_of(bad);
  bad = doc;
  bad["beams"] = json::array();
  EXPECT_NE(error_of(bad).find("beams: unknown key"), std::string::npos);
  bad = doc;
  bad["classification"]["table"]["points"][0]["alpha"] = 1;
  EXPECT_NE(error_of(bad).find("classification.table.points[0].alpha: unknown key"), std::string::npos) << error_of(bad);
  bad = doc;
  bad["version"] = kSceneFileVersion + 1;
  EXPECT_NE(error_of(bad).find("newer than this RenderVox reads"), std::string::npos);
  bad = doc;
  bad.erase("format");
  EXPECT_NE(error_of(bad).find("not a RenderVox scene"), std::string::npos);
  bad = doc;
  bad["camera"]["zoom"] = "big";
  EXPECT_NE(error_of(bad).find("camera.zoom: expected a number"), std::string::npos);
  bad = doc;
  bad["objects"][1]["opacity"] = 1.5;
  EXPECT_NE(error_of(bad).find("objects[1].opacity: must lie in 0..1"), std::string::npos);
  bad = doc;
  bad["objects"][0]["sphere"] = {{"radius_mm", 3}};
  EXPECT_NE(error_of(bad).find("objects[0]: needs exactly one of"), std::string::npos);
  bad = doc;
  bad["viewport"]["width"] = 0;
  EXPECT_NE(error_of(bad).find("camera.size"), std::string::npos) << error_of(bad);
  EXPECT_NE(error_of(json::array()).find("expected a JSON object"), std::string::npos);
  auto missing = read_scene_file(dir_ + "/none.rvxscene");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("none.rvxscene"), std::string::npos);
}

TEST_F(SceneFile, LoadingResolvesTheDescriptionInPlace) {
  SceneRequest request;
  request.demo = true;
  auto d = describe_request(request);
  ASSERT_TRUE(d.ok()) << d.error();
  ASSERT_EQ(d->objects.size(), 1u);  // the demo's instrument
  EXPECT_FALSE(d->classification.table);
  auto loaded = load_scene(*d);
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  ASSERT_TRUE(d->classification.table);  // the demo's table, inline
  EXPECT_EQ(*d->classification.table, loaded->scene.transfer_function);
  ASSERT_TRUE(d->objects[0].color && d->objects[0].opacity);
  EXPECT_EQ(d->objects[0].name, "instrument");
  // A failing load leaves the description as it was.
  SceneDescription bad = *d;
  bad.objects.push_back({});
  bad.objects.back().path = dir_ + "/missing.stl";
  const SceneDescription before = bad;
  EXPECT_FALSE(load_scene(bad).ok());
  EXPECT_TRUE(bad == before);
}

TEST_F(SceneFile, RadiotherapyRoundTrips) {
  SceneDescription d;
  d.volume_path = "/data/ct";
  RadiotherapyChoice& rt = d.radiotherapy;
  rt.rtplan_path = "/data/plan.dcm";
  rt.beam_filter = "AP,2";
  rt.arc = true;
  ManualBeam m;
  m.beam.name = "boost";
  m.beam.number = 7;
  m.beam.sad_mm = 1000.0;
  BeamControlPoint cp;
  cp.gantry_deg = 45.0;
  cp.collimator_deg = 10.0;
  cp.couch_deg = 270.0;
  cp.isocenter_mm = {1.5, -2.0, 30.0};
  cp.x1_mm = -20.0;
  cp.x2_mm = 25.0;
  cp.y1_mm = -15.0;
  cp.y2_mm = 10.0;
  m.beam.control_points = {cp};
  m.beam.patient_position = PatientPosition::ffs;
  m.style.color = glm::vec3(0.25f, 0.5f, 1.0f);
  m.style.highlight = false;
  rt.beams = {m};
  BeamStyle all;
  all.surface_opacity = 0.5f;
  BeamStyle ap;
  ap.surface = false;
  ap.tint_strength = 0.75f;
  rt.beam_styles = {{"", all}, {"1", ap}};
  TargetSphere t;
  t.center_mm = {0.0, 10.0, -5.0};
  t.radius_mm = 12.5;
  t.opacity = 0.5f;
  rt.spheres = {t};
  rt.rtstruct_path = "/data/rs.dcm";
  rt.roi_filter = "PTV";
  rt.rtstruct_surfaces = true;
  auto back = parse_scene_json(scene_json(d, "/data"), "s.rvxscene", "/data");
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_TRUE(back->radiotherapy == d.radiotherapy);
  EXPECT_EQ(back->radiotherapy.beams[0].beam.control_points[0].couch_deg, 270.0);

  // Unknown keys inside are refused by name, as everywhere.
  auto bad = parse_scene_json(R"({"format": "rendervox-scene", "version": 1, "radiotherapy": {"beams": [
      {"gantry_deg": 0, "isocenter_mm": [0, 0, 0], "jaws_mm": [-1, 1, -1, 1], "wedge": 1}]}})",
                              "s.rvxscene", "/data");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), "s.rvxscene: radiotherapy.beams[0].wedge: unknown key");
}

}  // namespace
}  // namespace rvx
