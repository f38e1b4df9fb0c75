// The VTK peer's parts: our camera in the volume's frame (checked by projecting points both
// ways), the image comparison and orientation check on images with known answers, and, where
// python3-vtk9 and a display (or xvfb-run) are there, a real VTK frame that lies on ours.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "bench/image_compare.h"
#include "bench/vtk_peer.h"
#include "render/caster.h"
#include "render/tiles.h"

namespace rvx {
namespace {

// An image with no symmetry: a ramp in x, another in y, and a block off the centre.
std::vector<std::uint8_t> asymmetric(int w, int h) {
  std::vector<std::uint8_t> rgb(std::size_t(w) * std::size_t(h) * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3;
      rgb[p] = std::uint8_t(10 + 7 * x);
      rgb[p + 1] = std::uint8_t(5 + 3 * y);
      rgb[p + 2] = (x > w / 4 && x < w / 2 && y > h / 6 && y < h / 3) ? 250 : 20;
    }
  return rgb;
}

std::vector<std::uint8_t> transformed(const std::vector<std::uint8_t>& rgb, int w, int h, bool mirror_x, int dx) {
  std::vector<std::uint8_t> out(rgb.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int sx = mirror_x ? w - 1 - x : x - dx;  // out(x) = in(x - dx): in(x) sits at out(x + dx)
      if (sx < 0 || sx >= w) continue;
      for (int c = 0; c < 3; ++c)
        out[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3 + std::size_t(c)] =
            rgb[(std::size_t(y) * std::size_t(w) + std::size_t(sx)) * 3 + std::size_t(c)];
    }
  return out;
}

TEST(ImageCompare, ErrorOverShownPixelsInPercent) {
  // Two shown pixels of a 4-pixel image; one differs by 51 in one channel (20 %).
  const std::vector<std::uint8_t> bg = {0, 0, 0};
  const std::vector<std::uint8_t> ref = {0, 0, 0, 100, 100, 100, 0, 0, 0, 200, 0, 0};
  const std::vector<std::uint8_t> img = {0, 0, 0, 100, 151, 100, 0, 0, 0, 200, 0, 0};
  const ErrorPct e = error_pct(img, ref, bg);
  EXPECT_NEAR(e.max, 20.0, 1e-9);
  EXPECT_NEAR(e.rmse, 100.0 * std::sqrt(51.0 * 51.0 / 6.0) / 255.0, 1e-9);  // 6 channels shown
  EXPECT_EQ(error_pct(ref, ref, bg).rmse, 0.0);
}

TEST(ImageCompare, AlignmentFindsFlipsAndShifts) {
  const int w = 24, h = 24;
  const auto a = asymmetric(w, h);
  EXPECT_TRUE(check_alignment(a, a, w, h).agrees());
  const Alignment mirrored = check_alignment(transformed(a, w, h, true, 0), a, w, h);
  EXPECT_EQ(mirrored.best, "mirror x");
  EXPECT_FALSE(mirrored.agrees());
  const Alignment shifted = check_alignment(transformed(a, w, h, false, 1), a, w, h);
  EXPECT_EQ(shifted.best, "identity");
  EXPECT_EQ(shifted.dx, 1);
  EXPECT_EQ(shifted.dy, 0);
}

// A point projects to the same pixel through our view (in patient mm) and through VTK's camera
// (in the volume's frame, right = direction of projection x up, mirrored when flagged).
void expect_same_projection(const VolumeGeometry& g, const Camera& cam) {
  const View view = make_view(cam, g.world_center(), 80.0);
  const VtkCamera vc = vtk_camera_of(view, g);
  ASSERT_TRUE(vc.parallel);
  const glm::dvec3 dop = glm::normalize(vc.focal_point - vc.position);
  const glm::dvec3 up = glm::normalize(vc.view_up - glm::dot(vc.view_up, dop) * dop);
  const glm::dvec3 right = glm::cross(dop, up);
  const double pixel = 2.0 * vc.parallel_scale_mm / double(cam.height);
  for (const glm::dvec3 ijk : {glm::dvec3(0, 0, 0), glm::dvec3(9, 2, 5), glm::dvec3(3, 17, 11), glm::dvec3(19, 19, 19)}) {
    const glm::dvec3 ours = view.project(g.index_to_world(ijk));
    const glm::dvec3 q = ijk * g.spacing_mm;  // VTK's world: index x spacing
    double x = 0.5 * cam.width + glm::dot(q - vc.position, right) / pixel;
    const double y = 0.5 * cam.height - glm::dot(q - vc.position, up) / pixel;
    if (vc.mirrored) x = cam.width - x;
    EXPECT_NEAR(x, ours.x, 1e-6);
    EXPECT_NEAR(y, ours.y, 1e-6);
  }
}

TEST(VtkCamera, ProjectsLikeOurView) {
  VolumeGeometry g;
  g.dims = {20, 20, 20};
  g.spacing_mm = {0.8, 1.1, 2.0};
  g.origin_mm = {-30.0, 12.0, 40.0};
  Camera cam;
  cam.width = 64;
  cam.height = 48;
  cam.azimuth_deg = 35;
  cam.elevation_deg = -20;
  cam.zoom = 1.3;
  expect_same_projection(g, cam);  // axis-aligned
  g.direction = glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(25.0), glm::normalize(glm::dvec3(1, 2, 3))));
  expect_same_projection(g, cam);  // oblique
  g.direction = glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1));
  EXPECT_FALSE(vtk_camera_of(make_view(cam, g.world_center(), 80.0), g).mirrored);  // NIfTI's RAS -> LPS
  expect_same_projection(g, cam);
  g.direction[2] = -g.direction[2];  // a left-handed grid (slices toward feet with rows flipped)
  EXPECT_TRUE(vtk_camera_of(make_view(cam, g.world_center(), 80.0), g).mirrored);
  expect_same_projection(g, cam);
}

// A real VTK frame of an asymmetric volume lies on ours and differs from it by sampling only.
TEST(VtkPeer, FrameLiesOnOurs) {
  auto peer = VtkPeer::start();
  if (!peer) GTEST_SKIP() << "VTK peer not available here: " << peer.error();
  Scene scene;
  Volume& v = scene.volume.emplace();
  v.geometry.dims = {32, 28, 24};
  v.geometry.spacing_mm = {1.0, 1.2, 1.5};
  v.geometry.origin_mm = {-15.0, 10.0, -20.0};
  std::vector<std::uint8_t> voxels(v.geometry.voxel_count(), 0);
  for (int k = 0; k < 24; ++k)
    for (int j = 0; j < 28; ++j)
      for (int i = 0; i < 32; ++i) {
        const bool ball = glm::length(glm::dvec3(i - 20, j - 12, k - 9)) < 7.0;
        const bool bar = i > 4 && i < 9 && k > 14;  // up and to the patient's right
        voxels[v.geometry.linear_index(i, j, k)] = ball ? 200 : bar ? 120 : 0;
      }
  v.voxels = voxels;
  scene.transfer_function.opacity_unit_distance_mm = 1.0;
  scene.transfer_function.points = {{50.0, {0.f, 0.f, 0.f, 0.f}}, {120.0, {0.2f, 0.6f, 1.f, 0.4f}}, {200.0, {1.f, 0.8f, 0.3f, 0.6f}}};
  Camera cam;
  cam.width = cam.height = 64;
  cam.azimuth_deg = 30;
  cam.elevation_deg = 15;
  RenderSettings rs;
  rs.step_mm = 0.5;
  // A right-handed grid and a left-handed one (slices stacked toward the feet): VTK's image of
  // the second is mirrored and mirrored back.
  for (const bool left_handed : {false, true}) {
    SCOPED_TRACE(left_handed ? "left-handed grid" : "right-handed grid");
    v.geometry.direction = glm::dmat3(1.0);
    if (left_handed) v.geometry.direction[2] = glm::dvec3(0, 0, -1);
    Image ours;
    ASSERT_TRUE(render(scene, cam, rs, ours).ok());
    ASSERT_TRUE(peer->load(v).ok());
    const BoundingSphere b = scene_bounds(scene, nullptr);
    VtkRenderSetup s;
    s.table = scene.transfer_function;
    s.step_mm = 0.5;
    s.width = s.height = 64;
    s.threads = 1;
    s.camera = vtk_camera_of(make_view(cam, b.center, b.radius_mm), v.geometry);
    EXPECT_EQ(s.camera.mirrored, left_handed);
    ASSERT_TRUE(peer->setup(s).ok());
    auto times = peer->render(2);
    ASSERT_TRUE(times.ok()) << times.error();
    EXPECT_EQ(times->wall_ms.size(), 2u);
    auto img = peer->image();
    ASSERT_TRUE(img.ok()) << img.error();
    const auto a = img->to_rgb8(), o = ours.to_rgb8();
    EXPECT_TRUE(check_alignment(a, o, 64, 64).agrees());
    EXPECT_LT(error_pct(a, o, {0, 0, 0}).rmse, 8.0);
  }
}

}  // namespace
}  // namespace rvx
