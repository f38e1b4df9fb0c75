// brute, rects and grid must give bitwise-identical images and the same intersections on any
// scene, under both projections and both ray-triangle tests; their counters must match the
// paper's definitions exactly.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "render/caster.h"
#include "render/frame_cache.h"
#include "render/surface/viewport_grid.h"
#include "scene/demo_scene.h"

namespace rvx {
namespace {

struct Frame {
  Image image;
  RenderStats stats;
};

Frame render_with(const Scene& scene, const Camera& camera, SurfaceMethod method,
                  IntersectTest test, int cells = 0) {
  RenderSettings s;
  s.method = method;
  s.intersect = test;
  s.cells = cells;
  s.threads = 2;
  Frame f;
  auto stats = render(scene, camera, s, f.image);
  EXPECT_TRUE(stats.ok()) << (stats.ok() ? "" : stats.error());
  if (stats.ok()) f.stats = *stats;
  return f;
}

bool bitwise_equal(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)) == 0;
}

// Renders with all three methods and checks identity and the exact counter relations.
void expect_methods_agree(const Scene& scene, const Camera& camera, IntersectTest test,
                          const std::string& what, int cells = 0) {
  SCOPED_TRACE(what);
  const Frame brute = render_with(scene, camera, SurfaceMethod::brute, test);
  const Frame rects = render_with(scene, camera, SurfaceMethod::rects, test);
  const Frame grid = render_with(scene, camera, SurfaceMethod::grid, test, cells);
  EXPECT_TRUE(bitwise_equal(brute.image, rects.image));
  EXPECT_TRUE(bitwise_equal(brute.image, grid.image));
  EXPECT_EQ(brute.stats.intercepted_faces, rects.stats.intercepted_faces);
  EXPECT_EQ(brute.stats.intercepted_faces, grid.stats.intercepted_faces);
  const std::uint64_t faces = brute.stats.faces;
  for (const Frame* f : {&brute, &rects, &grid}) {
    EXPECT_EQ(f->stats.rays + f->stats.rays_skipped, std::uint64_t(camera.width) * camera.height);
    EXPECT_EQ(f->stats.rays, brute.stats.rays);
  }
  // Brute force tests every face on every ray; rects test every rectangle on every ray.
  EXPECT_EQ(brute.stats.ray_face_tests, faces > 0 ? brute.stats.rays * faces : 0);
  EXPECT_EQ(brute.stats.pixel_rect_tests, 0u);
  EXPECT_EQ(rects.stats.pixel_rect_tests, faces > 0 ? rects.stats.rays * faces : 0);
  // rects and grid test exactly the faces whose rectangle holds the pixel.
  EXPECT_EQ(rects.stats.ray_face_tests, grid.stats.ray_face_tests);
  EXPECT_LE(grid.stats.pixel_rect_tests, rects.stats.pixel_rect_tests);
  EXPECT_GE(grid.stats.pixel_rect_tests, grid.stats.ray_face_tests);
  EXPECT_LE(rects.stats.ray_face_tests, brute.stats.ray_face_tests);
  EXPECT_GT(grid.stats.cells, 0u);
  EXPECT_EQ(brute.stats.hits_dropped, 0u);
}

TEST(SurfaceMethods, DemoSceneIdenticalAcrossMethods) {
  const Scene scene = make_demo_scene();
  Camera cam;
  cam.width = 96;
  cam.height = 80;
  cam.azimuth_deg = 30;
  cam.elevation_deg = 15;
  for (IntersectTest test : {IntersectTest::badouel, IntersectTest::watertight}) {
    expect_methods_agree(scene, cam, test, std::string("parallel ") + to_string(test));
    expect_methods_agree(scene, cam, test, std::string("parallel 1024 cells ") + to_string(test), 1024);
  }
  cam.projection = Projection::perspective;
  cam.fov_deg = 40;
  cam.zoom = 1.5;
  expect_methods_agree(scene, cam, IntersectTest::badouel, "perspective");
}

// Random meshes, random views and sizes, both projections, cameras inside meshes (faces crossing
// the near plane), degenerate triangles.
TEST(SurfaceMethods, RandomScenesIdenticalAcrossMethods) {
  std::mt19937 rng(20260101);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 80; ++trial) {
    Scene scene;
    const int meshes = 1 + int(u(rng) * 3);
    for (int m = 0; m < meshes; ++m) {
      TriangleMesh mesh;
      const double kind = u(rng);
      const glm::dvec3 c(u(rng) * 40 - 20, u(rng) * 40 - 20, u(rng) * 40 - 20);
      if (kind < 0.35) {
        mesh = make_sphere(c, 5 + 25 * u(rng), 3 + int(u(rng) * 12), 3 + int(u(rng) * 16));
      } else if (kind < 0.6) {
        mesh = make_box(c - glm::dvec3(3 + 20 * u(rng)), c + glm::dvec3(3 + 20 * u(rng)));
      } else {
        // Triangle soup, some faces degenerate (repeated or collinear vertices).
        const int n = 5 + int(u(rng) * 60);
        for (int i = 0; i < 3 * n; ++i)
          mesh.vertices.push_back(glm::vec3(c + glm::dvec3(u(rng), u(rng), u(rng)) * 50.0 - 25.0));
        for (int i = 0; i < n; ++i) {
          glm::uvec3 t(3 * i, 3 * i + 1, 3 * i + 2);
          if (i % 7 == 3) t.z = t.y;
          if (i % 11 == 5) mesh.vertices[t.z] = 0.5f * (mesh.vertices[t.x] + mesh.vertices[t.y]);
          mesh.triangles.push_back(t);
        }
      }
      mesh.rgba = glm::vec4(u(rng), u(rng), u(rng), 0.2 + 0.6 * u(rng));
      scene.meshes.push_back(std::move(mesh));
    }
    if (trial % 4 == 0) {
      // A small volume so hits and samples are merged too.
      Volume v;
      v.geometry.dims = {9, 7, 8};
      v.geometry.spacing_mm = {6.0, 7.0, 5.0};
      v.geometry.origin_mm = {-24, -21, -18};
      std::vector<float> vox(v.geometry.voxel_count());
      for (auto& x : vox) x = float(u(rng) * 100);
      v.voxels = std::move(vox);
      scene.volume = std::move(v);
      scene.transfer_function.points = {{0.0, {0, 0, 0, 0}}, {100.0, {1, 0.5, 0.2, 0.05}}};
    }
    Camera cam;
    cam.width = 17 + int(u(rng) * 70);
    cam.height = 17 + int(u(rng) * 70);
    cam.azimuth_deg = u(rng) * 360;
    cam.elevation_deg = u(rng) * 180 - 90;
    cam.zoom = 0.5 + 2.0 * u(rng);
    if (trial % 2 == 1) {
      cam.projection = Projection::perspective;
      cam.fov_deg = 10 + 100 * u(rng);
      // Large zooms put the eye inside the scene's bounding sphere, often inside a mesh.
      if (trial % 3 == 0) cam.zoom = 3 + 10 * u(rng);
    }
    const IntersectTest test = trial % 3 == 2 ? IntersectTest::watertight : IntersectTest::badouel;
    const int cells = trial % 5 == 0 ? 1 + int(u(rng) * 300) : 0;
    expect_methods_agree(scene, cam, test, "trial " + std::to_string(trial), cells);
  }
}

// Camera inside a closed sphere: every ray leaves it once, so with the watertight test every
// pixel sees exactly one face; faces behind the eye cross the near plane.
TEST(SurfaceMethods, CameraInsideClosedMeshSeesOneFacePerRay) {
  Scene scene;
  scene.meshes.push_back(make_sphere({0, 0, 0}, 50, 24, 32));
  scene.meshes.back().rgba = {1, 1, 1, 0.5};
  // A small mesh far away sets the bounding sphere so that the eye lands at the sphere's centre.
  Camera cam;
  cam.projection = Projection::perspective;
  cam.width = 48;
  cam.height = 40;
  cam.fov_deg = 90;
  // distance = r / sin(fov/2) / zoom; the scene centre is the sphere centre: a huge zoom puts the
  // eye within 1e-3 r of the centre.
  cam.zoom = 1e3;
  for (auto method : {SurfaceMethod::brute, SurfaceMethod::rects, SurfaceMethod::grid}) {
    const Frame f = render_with(scene, cam, method, IntersectTest::watertight);
    EXPECT_EQ(f.stats.rays, std::uint64_t(cam.width) * cam.height) << to_string(method);
    EXPECT_EQ(f.stats.intercepted_faces, f.stats.rays) << to_string(method);
    for (const auto& p : f.image.pixels) ASSERT_FLOAT_EQ(p.a, 0.5f);
  }
  expect_methods_agree(scene, cam, IntersectTest::badouel, "inside, badouel");
}

// Axis-aligned box seen from the front: the rays that meet it are exactly the pixel centres
// inside its projected rectangle, and each meets two faces (front and back).
TEST(SurfaceMethods, ExactCountsThroughClosedBox) {
  Scene scene;
  // Box [-10, 10] x [-5, 5] x [-7.3, 7.3]; centred so the view centre is the box centre.
  scene.meshes.push_back(make_box({-10, -5, -7.3}, {10, 5, 7.3}));
  scene.meshes.back().rgba = {1, 0, 0, 0.5};
  Camera cam;
  cam.width = 101;
  cam.height = 77;
  const BoundingSphere b = scene.bounds();
  const View view = make_view(cam, b.center, b.radius_mm);
  // Independent count: pixel centres whose parallel rays fall inside x in [-10, 10], z in [-7.3, 7.3].
  std::uint64_t inside = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const double wx = (x + 0.5 - 0.5 * cam.width) * view.pixel_size_mm;
      const double wz = (0.5 * cam.height - (y + 0.5)) * view.pixel_size_mm;
      if (std::abs(wx) < 10 && std::abs(wz) < 7.3) ++inside;
    }
  ASSERT_GT(inside, 100u);
  for (auto test : {IntersectTest::badouel, IntersectTest::watertight}) {
    const Frame f = render_with(scene, cam, SurfaceMethod::grid, test);
    // Two hits at opacity 0.5 give 0.75; Badouel may count a face twice where a ray goes
    // through a shared diagonal (more than 0.75), the watertight test never does.
    std::uint64_t two_hits = 0, at_least_two = 0;
    for (const auto& p : f.image.pixels) {
      two_hits += std::abs(p.a - 0.75f) < 1e-6f;
      at_least_two += p.a > 0.75f - 1e-6f;
    }
    EXPECT_EQ(at_least_two, inside) << to_string(test);
    if (test == IntersectTest::watertight) {
      EXPECT_EQ(two_hits, inside);
      EXPECT_EQ(f.stats.intercepted_faces, 2 * inside);
    }
    const Frame brute = render_with(scene, cam, SurfaceMethod::brute, test);
    EXPECT_EQ(brute.stats.ray_face_tests, brute.stats.rays * 12);
  }
}

// Zero-area faces, faces edge-on to the rays and faces far outside the volume change nothing
// where their rays do not go: adding them leaves the image bitwise equal.
TEST(SurfaceMethods, DegenerateAndEdgeOnFacesAreHarmless) {
  Scene base = make_demo_scene();
  Scene extra = base;
  TriangleMesh junk;
  junk.name = "junk";
  junk.vertices = {{0, 0, 0}, {10, 0, 0}, {20, 0, 0},             // collinear
                   {5, 5, 5}, {5, 5, 5}, {5, 5, 5},               // a point
                   {30, -80, -20}, {30, 80, -20}, {30, 80, 20},   // x = 30 plane: edge-on to +y rays
                   {-60, -50, 40}, {-60, 50, 40}, {-60, 50, 60},  // x = -60 plane
                   {1, 2, 3}};
  junk.triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {9, 10, 11}, {12, 12, 12}, {0, 0, 1}};
  extra.meshes.push_back(junk);
  Camera cam;  // anterior view: rays along +y exactly
  cam.width = 64;
  cam.height = 64;
  for (auto test : {IntersectTest::badouel, IntersectTest::watertight})
    for (auto method : {SurfaceMethod::brute, SurfaceMethod::rects, SurfaceMethod::grid}) {
      const Frame a = render_with(base, cam, method, test);
      const Frame b = render_with(extra, cam, method, test);
      EXPECT_TRUE(bitwise_equal(a.image, b.image)) << to_string(method) << " " << to_string(test);
      EXPECT_EQ(a.stats.intercepted_faces, b.stats.intercepted_faces);
      for (const auto& p : b.image.pixels)
        ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a));
    }
  // A mesh far outside the volume: pixels away from it are unchanged, its own pixels are hit.
  Scene far = base;
  far.meshes.push_back(make_box({150, -10, -10}, {170, 10, 10}));
  for (auto method : {SurfaceMethod::brute, SurfaceMethod::grid}) {
    const Frame f = render_with(far, cam, method, IntersectTest::watertight);
    EXPECT_GT(f.stats.intercepted_faces, render_with(base, cam, method, IntersectTest::watertight)
                                             .stats.intercepted_faces);
    for (const auto& p : f.image.pixels) ASSERT_TRUE(std::isfinite(p.a) && p.a <= 1.f);
  }
}

TEST(SurfaceMethods, MeshWithoutVolumeAndEmptyScene) {
  Scene scene;
  Camera cam;
  cam.width = 20;
  cam.height = 10;
  const Frame f = render_with(scene, cam, SurfaceMethod::grid, IntersectTest::watertight);
  EXPECT_EQ(f.stats.rays, 0u);
  EXPECT_EQ(f.stats.rays_skipped, 200u);
}

}  // namespace
}  // namespace rvx

namespace rvx {
namespace {

// Faces prepared once and handed to render() give the very same frame as per-frame preparation.
TEST(SurfaceMethods, PreparedFacesReusedAcrossFrames) {
  const Scene scene = make_demo_scene();
  const PreparedFaces prepared = prepare_faces(scene.meshes);
  Camera cam;
  cam.width = 64;
  cam.height = 48;
  for (double az : {0.0, 70.0}) {
    cam.azimuth_deg = az;
    RenderSettings s;
    Image a, b;
    auto sa = render(scene, cam, s, a);
    s.prepared_faces = &prepared;
    auto sb = render(scene, cam, s, b);
    ASSERT_TRUE(sa.ok() && sb.ok());
    EXPECT_TRUE(bitwise_equal(a, b));
    EXPECT_EQ(sa->intercepted_faces, sb->intercepted_faces);
  }
}

}  // namespace
}  // namespace rvx

namespace rvx {
namespace {

// One FrameCache through frames of different scenes, sizes, projections and methods: its reused
// buffers (rectangles, live faces, cell lists, bricks) must never leak one frame into the next.
TEST(SurfaceMethods, FrameCacheReusedAcrossScenesGivesFreshFrames) {
  Scene demo = make_demo_scene();
  Scene sphere;
  sphere.meshes.push_back(make_sphere({0, 0, 0}, 60.0, 90, 180));  // 31,860 faces
  sphere.meshes[0].rgba = {0.8f, 0.3f, 0.2f, 0.4f};
  Scene box;
  box.meshes.push_back(make_box({-5, -5, -5}, {5, 8, 3}));
  struct Step {
    const Scene* scene;
    int w, h;
    Projection projection;
    SurfaceMethod method;
    int cells;
  };
  const Step steps[] = {
      {&demo, 64, 48, Projection::parallel, SurfaceMethod::grid, 0},
      {&sphere, 96, 96, Projection::parallel, SurfaceMethod::grid, 0},
      {&box, 20, 23, Projection::perspective, SurfaceMethod::grid, 7},
      {&sphere, 50, 70, Projection::perspective, SurfaceMethod::rects, 0},
      {&demo, 64, 48, Projection::perspective, SurfaceMethod::grid, 1024},
      {&box, 31, 17, Projection::parallel, SurfaceMethod::rects, 0},
      {&demo, 40, 40, Projection::parallel, SurfaceMethod::grid, 0},
  };
  FrameCache cache;
  for (const Step& st : steps) {
    Camera cam;
    cam.width = st.w;
    cam.height = st.h;
    cam.projection = st.projection;
    cam.azimuth_deg = 25;
    cam.elevation_deg = 10;
    RenderSettings s;
    s.method = st.method;
    s.cells = st.cells;
    Image fresh, reused;
    auto a = render(*st.scene, cam, s, fresh);
    s.cache = &cache;
    auto b = render(*st.scene, cam, s, reused);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(bitwise_equal(fresh, reused)) << st.w << "x" << st.h;
    EXPECT_EQ(a->intercepted_faces, b->intercepted_faces);
    EXPECT_EQ(a->pixel_rect_tests, b->pixel_rect_tests);
    EXPECT_EQ(a->ray_face_tests, b->ray_face_tests);
  }
}

}  // namespace
}  // namespace rvx
