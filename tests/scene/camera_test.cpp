#include <gtest/gtest.h>

#include <cmath>

#include "scene/camera.h"

namespace rvx {
namespace {

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i;
}

TEST(Camera, AnteriorViewOrientationInLps) {
  Camera cam;
  cam.width = cam.height = 100;
  const View v = make_view(cam, glm::dvec3(0.0), 50.0);
  expect_near(v.forward, {0, 1, 0}, 1e-12);  // looking toward posterior
  expect_near(v.right, {1, 0, 0}, 1e-12);    // patient's left on the image's right
  expect_near(v.up, {0, 0, 1}, 1e-12);       // superior up
  // A point on the patient's left and superior projects right of and above the centre.
  const glm::dvec3 p = v.project({10.0, 0.0, 20.0});
  EXPECT_GT(p.x, 50.0);
  EXPECT_LT(p.y, 50.0);
  // zoom 1: the sphere's diameter (100 mm) spans the 100 pixels.
  EXPECT_NEAR(v.pixel_size_mm, 1.0, 1e-12);
}

TEST(Camera, AzimuthTurnsAboutSuperiorAxis) {
  Camera cam;
  cam.azimuth_deg = 90.0;
  const View v = make_view(cam, glm::dvec3(0.0), 50.0);
  expect_near(v.forward, {1, 0, 0}, 1e-12);
  expect_near(v.up, {0, 0, 1}, 1e-12);
  cam.azimuth_deg = 0.0;
  cam.elevation_deg = 90.0;  // from above: looking toward inferior, posterior up in the image
  const View top = make_view(cam, glm::dvec3(0.0), 50.0);
  expect_near(top.forward, {0, 0, -1}, 1e-12);
  expect_near(top.up, {0, 1, 0}, 1e-12);
}

TEST(Camera, PanShiftsTheSceneAcrossTheImage) {
  Camera cam;
  cam.width = cam.height = 100;  // 1 mm per pixel for a 50 mm sphere
  cam.pan_mm = {10.0, 5.0};
  for (Projection p : {Projection::parallel, Projection::perspective}) {
    cam.projection = p;
    const View v = make_view(cam, glm::dvec3(0.0), 50.0);
    const glm::dvec3 c = v.project(glm::dvec3(0.0));
    if (p == Projection::parallel) {
      EXPECT_NEAR(c.x, 60.0, 1e-9);  // 10 mm right
      EXPECT_NEAR(c.y, 45.0, 1e-9);  // 5 mm up
    } else {
      EXPECT_GT(c.x, 50.0);
      EXPECT_LT(c.y, 50.0);
    }
    expect_near(v.forward, {0, 1, 0}, 1e-12);  // the direction of view stays
  }
  cam.pan_mm.x = std::nan("");
  EXPECT_TRUE(cam.validate().has_value());
}

class ProjectionRoundTrip : public ::testing::TestWithParam<Projection> {};

TEST_P(ProjectionRoundTrip, PointsOnPixelRayProjectToThePixel) {
  Camera cam;
  cam.projection = GetParam();
  cam.width = 320;
  cam.height = 200;
  cam.azimuth_deg = 37.0;
  cam.elevation_deg = -21.0;
  cam.zoom = 1.7;
  const View v = make_view(cam, glm::dvec3(12.0, -4.0, 30.0), 80.0);
  for (const glm::dvec2 px : {glm::dvec2(0.5, 0.5), glm::dvec2(160.0, 100.0), glm::dvec2(319.5, 13.25)}) {
    const Ray r = v.ray(px.x, px.y);
    EXPECT_NEAR(glm::length(r.dir), 1.0, 1e-12);
    for (double t : {r.t_min + 1.0, 150.0, 300.0}) {
      const glm::dvec3 s = v.project(r.origin + t * r.dir);
      EXPECT_NEAR(s.x, px.x, 1e-9);
      EXPECT_NEAR(s.y, px.y, 1e-9);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Both, ProjectionRoundTrip,
                         ::testing::Values(Projection::parallel, Projection::perspective));

TEST(Camera, ValidateRejectsBadSizes) {
  Camera cam;
  cam.width = 0;
  ASSERT_TRUE(cam.validate().has_value());
  EXPECT_EQ(cam.validate()->field, "camera.size");
  cam.width = 10;
  cam.zoom = -1.0;
  ASSERT_TRUE(cam.validate().has_value());
  EXPECT_EQ(cam.validate()->field, "zoom");
}

}  // namespace
}  // namespace rvx
