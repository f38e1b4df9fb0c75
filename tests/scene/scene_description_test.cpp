// The scene description: placements, composing a scene, validation, orientation letters.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/orientation.h"
#include "scene/scene_description.h"

namespace rvx {
namespace {

TEST(MeshPlacement, IsTranslateRotateZYXScaleThenBase) {
  MeshPlacement p;
  p.translate_mm = {10, 20, 30};
  p.rotate_deg = {90, 0, 0};
  p.scale = {2, 2, 2};
  // (1, 0, 0) scaled to (2, 0, 0), unchanged by a rotation about x, then translated.
  EXPECT_NEAR(glm::distance(glm::dvec3(p.matrix() * glm::dvec4(1, 0, 0, 1)), glm::dvec3(12, 20, 30)), 0.0, 1e-12);
  // (0, 1, 0) scaled to (0, 2, 0), turned 90 degrees about x onto (0, 0, 2).
  EXPECT_NEAR(glm::distance(glm::dvec3(p.matrix() * glm::dvec4(0, 1, 0, 1)), glm::dvec3(10, 20, 32)), 0.0, 1e-12);
  p.base = glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, 5));  // applied first
  EXPECT_NEAR(glm::distance(glm::dvec3(p.matrix() * glm::dvec4(0, 0, 0, 1)), glm::dvec3(10, 10, 30)), 0.0, 1e-12);
  p.scale.y = 0.0;
  EXPECT_NE(p.validate(), "");
}

TEST(ComposeScene, PlacesAndColoursTheVisibleObjectsOnly) {
  SceneDescription d;
  SceneObject a;
  a.shape = SceneObject::Shape::sphere;
  a.color = glm::vec3(1.f, 0.f, 0.f);
  a.opacity = 0.25f;
  a.placement.translate_mm = {5, 0, 0};
  SceneObject hidden = a;
  hidden.visible = false;
  d.objects = {a, hidden};
  d.background = {0.1f, 0.2f, 0.3f};
  d.classification.table = TransferFunction{{{0.0, glm::vec4(0.f)}, {1.0, glm::vec4(1.f)}}, 2.0};
  const TriangleMesh unit = make_sphere_object(1.0);
  Scene scene;
  compose_scene(d, std::vector<TriangleMesh>{unit, unit}, scene);
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].rgba, glm::vec4(1.f, 0.f, 0.f, 0.25f));
  EXPECT_EQ(scene.meshes[0].transform, a.placement.matrix());
  EXPECT_EQ(scene.background, d.background);
  EXPECT_EQ(scene.transfer_function.opacity_unit_distance_mm, 2.0);
  // A mesh that comes with its own placement (a demo mesh) is moved from there.
  TriangleMesh placed = unit;
  placed.transform = glm::translate(glm::dmat4(1.0), glm::dvec3(0, 7, 0));
  compose_scene(d, std::vector<TriangleMesh>{placed, unit}, scene);
  EXPECT_EQ(scene.meshes[0].transform, a.placement.matrix() * placed.transform);
}

TEST(SceneDescription, ValidateNamesTheField) {
  SceneDescription d;
  EXPECT_EQ(d.validate(), "");
  SceneObject o;
  o.shape = SceneObject::Shape::file;
  d.objects = {o};
  EXPECT_EQ(d.validate(), "objects[0].path: missing");
  d.objects[0].path = "x.stl";
  d.objects[0].opacity = 2.f;
  EXPECT_EQ(d.validate(), "objects[0].opacity: must lie in 0..1");
  d.objects.clear();
  d.render.ert_threshold = 0.0;
  EXPECT_EQ(d.validate(), "render.ert_threshold: must lie in (0, 1]");
}

TEST(SceneDescription, DisplayNameAndSummary) {
  SceneDescription d;
  d.volume_path = "/data/ct/head.nii.gz";
  d.classification.source = "ct-bone";
  EXPECT_EQ(d.classification.display_name(), "ct-bone");
  d.classification.edited = true;
  EXPECT_EQ(d.classification.display_name(), "ct-bone (edited)");
  d.classification.source = "/tables/mine.json";
  EXPECT_EQ(d.classification.display_name(), "mine.json (edited)");
  const std::string summary = rendering_summary(d);
  EXPECT_NE(summary.find("volume head.nii.gz"), std::string::npos) << summary;
  EXPECT_NE(summary.find("azimuth 0"), std::string::npos) << summary;
}

TEST(Orientation, EdgesOfTheStandardViews) {
  Camera c;
  ViewOrientation o = view_orientation(c);  // anterior: patient's left on the right, superior up
  EXPECT_EQ(o.right, "L");
  EXPECT_EQ(o.left, "R");
  EXPECT_EQ(o.top, "S");
  EXPECT_EQ(o.bottom, "I");
  c.azimuth_deg = 90.0;  // from the patient's right: the face on the image's right
  o = view_orientation(c);
  EXPECT_EQ(o.right, "A");
  EXPECT_EQ(o.left, "P");
  c.azimuth_deg = 0.0;
  c.elevation_deg = -90.0;  // from below: anterior up, left on the right (as axial images)
  o = view_orientation(c);
  EXPECT_EQ(o.top, "A");
  EXPECT_EQ(o.right, "L");
  c.azimuth_deg = 45.0;
  c.elevation_deg = 0.0;
  EXPECT_EQ(view_orientation(c).right.size(), 2u);  // oblique: two letters
  EXPECT_EQ(patient_direction({0, 0, -1}, DirectionLetters::dicom), "F");
  EXPECT_EQ(patient_direction({0.2, -1, 0}), "A");
}

}  // namespace
}  // namespace rvx
