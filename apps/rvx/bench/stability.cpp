#include "bench/stability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "bench/closed_mesh_rays.h"
#include "bench/surface_pass.h"
#include "render/caster.h"
#include "render/frame_cache_parts.h"
#include "render/surface/brute.h"
#include "scene/demo_scene.h"

namespace rvx {
namespace {

// --- scenes ---------------------------------------------------------------------------------

// n^3 voxels of `spacing_mm`, voxel (0,0,0) at `origin_mm`, values f(world position).
template <class F>
Volume field_volume(int n, double spacing_mm, const glm::dvec3& origin_mm, F f) {
  Volume v;
  v.geometry.dims = {n, n, n};
  v.geometry.spacing_mm = glm::dvec3(spacing_mm);
  v.geometry.origin_mm = origin_mm;
  std::vector<float> voxels(v.geometry.voxel_count());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        voxels[v.geometry.linear_index(i, j, k)] = float(f(v.geometry.index_to_world({double(i), double(j), double(k)})));
  v.voxels = std::move(voxels);
  return v;
}

// A sphere of radius r about c as a field (r - distance): soft tissue inside, air outside.
TransferFunction sphere_table(float a) {
  TransferFunction tf;
  tf.opacity_unit_distance_mm = 1.0;
  tf.points = {{-1.0, {0.9f, 0.7f, 0.6f, 0.f}}, {0.0, {0.9f, 0.7f, 0.6f, a}}, {30.0, {0.7f, 0.8f, 1.f, a}}};
  return tf;
}

TriangleMesh colored(TriangleMesh m, glm::vec4 rgba, std::string name) {
  m.rgba = rgba;
  m.name = std::move(name);
  return m;
}

TriangleMesh translated(TriangleMesh m, const glm::dvec3& offset) {
  m.transform = glm::translate(glm::dmat4(1.0), offset) * m.transform;
  return m;
}

// Closed box of side `side_mm` about the origin whose top face holds a sliver: the diagonal's
// midpoint moved `sliver_mm` off it, so one triangle is side * sqrt(2) long and sliver_mm wide.
TriangleMesh sliver_box(double side_mm, double sliver_mm) {
  TriangleMesh m = make_box(glm::dvec3(-0.5 * side_mm), glm::dvec3(0.5 * side_mm));
  // make_box's top face (+z) is vertices 4, 5, 7, 6 as two triangles; replace them.
  std::vector<glm::uvec3> keep;
  for (const auto& t : m.triangles)
    if (!(m.vertices[t.x].z > 0.f && m.vertices[t.y].z > 0.f && m.vertices[t.z].z > 0.f)) keep.push_back(t);
  m.triangles = keep;
  const unsigned c0 = 4, c1 = 5, c2 = 7, c3 = 6;  // (-,-), (+,-), (+,+), (-,+) at z = +side/2
  const double s = std::sqrt(0.5) * sliver_mm;     // toward c1 = (+, -)
  const unsigned p = unsigned(m.vertices.size());
  m.vertices.push_back(glm::vec3(float(s), float(-s), float(0.5 * side_mm)));
  m.triangles.push_back({c0, c1, p});
  m.triangles.push_back({p, c1, c2});
  m.triangles.push_back({c0, p, c2});  // the sliver
  m.triangles.push_back({c0, c2, c3});
  return m;
}

struct Case {
  std::string name, variant;
  Scene scene;
  Camera camera;
  RenderSettings settings;
  std::optional<Scene> reference_scene;       // default: the scene
  std::optional<RenderSettings> reference_settings;  // default: the settings
};

Case make_case(std::string name, std::string variant, Scene scene, Camera camera) {
  Case c;
  c.name = std::move(name);
  c.variant = std::move(variant);
  c.scene = std::move(scene);
  c.camera = camera;
  return c;
}

Camera parallel_camera(int size, double az, double el, double zoom = 1.0) {
  Camera c;
  c.width = c.height = size;
  c.azimuth_deg = az;
  c.elevation_deg = el;
  c.zoom = zoom;
  return c;
}

std::string zoom_text(double z) {
  std::ostringstream o;
  o << z;
  return o.str();
}

std::vector<Case> make_cases(bool quick) {
  std::vector<Case> cases;
  const int px = quick ? 48 : 128;
  const glm::vec4 amber(0.9f, 0.6f, 0.3f, 0.5f), teal(0.2f, 0.8f, 0.7f, 0.5f), violet(0.6f, 0.3f, 0.9f, 0.5f);

  {
    // Axis-aligned grid cube seen along +y with pixel centres exactly on its vertex lines: rays
    // through shared edges and vertices of the front and back faces, and inside the planes of the
    // four side faces (edge-on). 33 px and a cube of side 8 put the pixel centres on integers.
    Scene s;
    s.meshes.push_back(colored(make_grid_cube(8), amber, "grid cube"));
    const double r = s.bounds().radius_mm;
    Case c = make_case("grazing", "axis-aligned, rays through edges, vertices and edge-on faces", s,
                       parallel_camera(33, 0.0, 0.0, 2.0 * r / 33.0));
    cases.push_back(c);
    c.variant = "tilted 1e-4 deg: rays nearly in the side faces' planes";
    c.camera.azimuth_deg = 1e-4;
    c.camera.elevation_deg = 1e-4;
    cases.push_back(c);
  }
  {
    Scene s;
    s.meshes.push_back(colored(make_sphere(glm::dvec3(0.0), 20.0, 24, 48), amber, "sphere"));
    cases.push_back(make_case("grazing", "sphere silhouette", s, parallel_camera(px, 17.0, 11.0)));
  }
  {
    // Two cubes sharing the face x = 8, and a third identical to the first: equal t at every
    // hit on the shared faces.
    Scene s;
    s.meshes.push_back(colored(make_grid_cube(8), amber, "cube A"));
    s.meshes.push_back(colored(translated(make_grid_cube(8), {8.0, 0.0, 0.0}), teal, "cube B"));
    s.meshes.push_back(colored(make_grid_cube(8), violet, "cube A'"));
    cases.push_back(make_case("coincident faces", "A|B share a face, A' = A; oblique", s, parallel_camera(px, 30.0, 20.0)));
    cases.push_back(make_case("coincident faces", "A|B share a face, A' = A; along the shared plane", s,
                              parallel_camera(px, 90.0, 0.0)));
  }
  {
    Scene s;
    s.meshes.push_back(colored(make_sphere({0.0, 0.0, 0.0}, 10.0, 24, 48), amber, "sphere 1"));
    s.meshes.push_back(colored(make_sphere({6.0, 0.0, 0.0}, 8.0, 24, 48), teal, "sphere 2"));
    s.meshes.push_back(colored(make_box({-3.0, -12.0, -3.0}, {9.0, 12.0, 3.0}), violet, "box"));
    cases.push_back(make_case("intersecting meshes", "two spheres and a box through both", s, parallel_camera(px, 25.0, 15.0)));
  }
  {
    // Faces exactly on voxel planes i = 10 and 11 (x = -6 and -5 mm), seen along +x: with the
    // step 1/2 voxel they also lie on segment boundaries (the box starts at index -0.5), with 1
    // voxel on sample positions. Reference: the mesh 1 um further along x.
    auto scene_at = [&](double shift) {
      Scene s;
      s.volume = field_volume(32, 1.0, glm::dvec3(-16.0), [](const glm::dvec3& p) { return 10.0 - glm::length(p); });
      s.transfer_function = sphere_table(0.08f);
      s.meshes.push_back(colored(make_box({-6.0 + shift, -8.0, -8.0}, {-5.0 + shift, 8.0, 8.0}), teal, "plate"));
      return s;
    };
    for (double step : {0.5, 1.0}) {
      Case c = make_case("surface on voxel plane", step == 0.5 ? "faces on segment boundaries (step 1/2 voxel)"
                                                               : "faces on sample positions (step 1 voxel)",
                         scene_at(0.0), parallel_camera(px, 90.0, 0.0));
      c.reference_scene = scene_at(1e-3);
      c.settings.step_mm = step;
      cases.push_back(c);
    }
  }
  {
    // Perspective camera inside the volume (and inside a closed sphere mesh): the eye is at
    // 160.6 / zoom mm from the centre of a 48 mm cube. Reference: step 1/16 voxel.
    for (double radius : {8.0, 22.0}) {
      Scene s;
      s.volume = field_volume(48, 1.0, glm::dvec3(-23.5), [](const glm::dvec3& p) { return 20.0 - glm::length(p); });
      s.transfer_function = sphere_table(0.03f);
      s.meshes.push_back(colored(make_sphere(glm::dvec3(0.0), radius, 24, 48), teal, "sphere"));
      Camera cam = parallel_camera(px, 30.0, 10.0, 10.0);
      cam.projection = Projection::perspective;
      Case c = make_case("camera inside", radius < 16.0 ? "inside the volume" : "inside the volume and a mesh", s, cam);
      RenderSettings ref;
      ref.step_mm = 1.0 / 16.0;
      c.reference_settings = ref;
      cases.push_back(c);
    }
  }
  {
    // A 1 m box whose top face holds a 1 um sliver through its centre, seen from above at
    // zooms up to 10^5 (pixels of 0.14 um there).
    Scene s;
    s.meshes.push_back(colored(sliver_box(1000.0, 1e-3), amber, "sliver box"));
    for (double zoom : quick ? std::vector<double>{1.0, 1e5} : std::vector<double>{1.0, 1e3, 1e5})
      cases.push_back(make_case("slivers", "1 um sliver beside 1 m faces, zoom " + zoom_text(zoom), s,
                                parallel_camera(px, 30.0, 60.0, zoom)));
  }
  {
    // The same scene about the origin and around -700 mm (as real plans place patients), at
    // zooms up to 10^4 onto a box corner at the scene centre (pixels of 0.06 um there).
    auto scene_at = [&](const glm::dvec3& offset) {
      Scene s;
      s.volume = field_volume(48, 1.0, glm::dvec3(-23.5) + offset,
                              [&](const glm::dvec3& p) { return 20.0 - glm::length(p - offset); });
      s.transfer_function = sphere_table(0.03f);
      s.meshes.push_back(colored(translated(make_box(glm::dvec3(0.0), glm::dvec3(10.0)), offset), amber, "box"));
      s.meshes.push_back(colored(translated(make_sphere(glm::dvec3(-6.0, 0.0, 0.0), 6.0, 24, 48), offset), teal, "sphere"));
      return s;
    };
    const glm::dvec3 far(-700.0, -700.0, -700.0);
    for (double zoom : quick ? std::vector<double>{1.0, 1e4} : std::vector<double>{1.0, 1e2, 1e3, 1e4}) {
      Case c = make_case("far from origin", "around -700 mm, zoom " + zoom_text(zoom), scene_at(far),
                         parallel_camera(px, 30.0, 20.0, zoom));
      c.reference_scene = scene_at(glm::dvec3(0.0));
      cases.push_back(c);
    }
    Camera persp = parallel_camera(px, 30.0, 20.0, 1.0);
    persp.projection = Projection::perspective;
    Case c = make_case("far from origin", "around -700 mm, perspective", scene_at(far), persp);
    c.reference_scene = scene_at(glm::dvec3(0.0));
    cases.push_back(c);
    cases.push_back(make_case("far from origin", "about the origin, zoom 1e4", scene_at(glm::dvec3(0.0)),
                              parallel_camera(px, 30.0, 20.0, 1e4)));
  }
  {
    // The demo (CT phantom, instrument) at steps 4 .. 1/8 voxel against 1/16 voxel.
    const Scene demo = make_demo_scene();
    const double voxel = demo.volume->geometry.min_spacing_mm();
    RenderSettings ref;
    ref.step_mm = voxel / 16.0;
    ref.ert_threshold = 1.0;
    for (double step : quick ? std::vector<double>{4.0, 1.0 / 8.0} : std::vector<double>{4.0, 2.0, 1.0, 0.5, 0.25, 0.125}) {
      Case c = make_case("steps", "demo, step " + (step >= 1.0 ? zoom_text(step) : "1/" + zoom_text(1.0 / step)) + " voxel",
                         demo, parallel_camera(px, 30.0, 15.0));
      c.reference_settings = ref;
      c.settings.step_mm = step * voxel;
      cases.push_back(c);
    }
    RenderSettings no_ert;
    no_ert.ert_threshold = 1.0;
    for (double ert : quick ? std::vector<double>{0.999999} : std::vector<double>{0.99, 0.999, 0.9999, 0.999999}) {
      std::ostringstream v;
      v << "demo, ERT " << ert;
      Case c = make_case("ERT near 1", v.str(), demo, parallel_camera(px, 30.0, 15.0));
      c.reference_settings = no_ert;
      c.settings.ert_threshold = ert;
      cases.push_back(c);
    }
  }
  {
    // Float voxels holding NaN and infinities (a reader keeps them): every 97th voxel.
    Scene s;
    s.volume = field_volume(32, 1.0, glm::dvec3(-15.5), [](const glm::dvec3& p) { return 12.0 - glm::length(p); });
    auto& v = std::get<std::vector<float>>(s.volume->voxels);
    const float bad[3] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity()};
    for (std::size_t i = 0; i < v.size(); i += 97) v[i] = bad[(i / 97) % 3];
    s.transfer_function = sphere_table(0.05f);
    s.meshes.push_back(colored(make_box(glm::dvec3(-4.0), glm::dvec3(4.0)), teal, "box"));
    for (bool shading : {false, true}) {
      Case c = make_case("non-finite voxels", shading ? "NaN and +-Inf voxels, shaded" : "NaN and +-Inf voxels", s,
                         parallel_camera(px, 30.0, 20.0));
      c.settings.shading = shading;
      cases.push_back(c);
    }
  }
  return cases;
}

// --- parity of the frame's rays ---------------------------------------------------------------

// Whether p lies inside the closed mesh (world triangles): crossings of a ray in double along a
// direction no case's geometry is aligned with.
bool inside_closed(const std::vector<glm::dvec3>& v, const std::vector<glm::uvec3>& tris, const glm::dvec3& p) {
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.5773502691896258, 0.5773502691896257, 0.5773502691896259) +
                                      glm::dvec3(1e-3, 2.3e-3, -1.7e-3));
  int crossings = 0;
  for (const auto& t : tris) {
    const glm::dvec3 a = v[t.x], e1 = v[t.y] - a, e2 = v[t.z] - a;
    const glm::dvec3 q = glm::cross(d, e2);
    const double det = glm::dot(e1, q);
    if (det == 0.0) continue;
    const double inv = 1.0 / det;
    const glm::dvec3 s = p - a;
    const double u = glm::dot(s, q) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const glm::dvec3 r = glm::cross(s, e1);
    const double w = glm::dot(d, r) * inv;
    if (w < 0.0 || u + w > 1.0) continue;
    if (glm::dot(e2, r) * inv > 0.0) ++crossings;
  }
  return crossings % 2 == 1;
}

struct Parity {
  std::uint64_t rays = 0, odd = 0, dropped = 0;
};

constexpr int kRunRays = 32;

template <IntersectTest Test, class Method>
Parity count_parity(const Method& method, const FrameRays& fr, const PreparedFaces& faces,
                    const std::vector<std::uint32_t>& inside_mask, std::uint32_t closed_mask) {
  Parity p;
  HitList hits[kRunRays];
  GeometryCounters counters;
  std::vector<std::uint32_t> count(faces.first_face.size());
  for (std::size_t i = 0; i < fr.rays.size();) {
    std::size_t n = 1;
    while (n < kRunRays && i + n < fr.rays.size() && fr.pixels[i + n].y == fr.pixels[i].y &&
           fr.pixels[i + n].x == fr.pixels[i].x + int(n))
      ++n;
    for (std::size_t k = 0; k < n; ++k) hits[k].clear();
    method.template collect_row<Test>(fr.pixels[i].x, fr.pixels[i].y, int(n), &fr.rays[i], hits, counters);
    for (std::size_t k = 0; k < n; ++k) {
      std::fill(count.begin(), count.end(), 0u);
      for (int h = 0; h < hits[k].count; ++h) ++count[faces.mesh_of_face[hits[k].hits[h].face]];
      std::uint32_t parity = 0;
      for (std::size_t m = 0; m + 1 < count.size(); ++m) parity |= (count[m] & 1u) << m;
      ++p.rays;
      p.odd += ((parity ^ inside_mask[i + k]) & closed_mask) != 0;
      p.dropped += hits[k].dropped;
      hits[k].dropped = 0;
    }
    i += n;
  }
  return p;
}

template <IntersectTest Test>
Parity parity_with(SurfaceMethod method, const FrameRays& fr, const PreparedFaces& faces,
                   const std::vector<std::uint32_t>& inside_mask, std::uint32_t closed_mask) {
  FrameCache cache;
  switch (method) {
    case SurfaceMethod::brute: {
      BruteForce b;
      b.prepare(faces);
      return count_parity<Test>(b, fr, faces, inside_mask, closed_mask);
    }
    case SurfaceMethod::rects: {
      BoundingRects& r = cache.parts().rects;
      r.prepare(faces, fr.view);
      return count_parity<Test>(r, fr, faces, inside_mask, closed_mask);
    }
    case SurfaceMethod::grid: {
      ViewportGrid& g = cache.parts().grid;
      g.prepare(faces, fr.view, 0);
      return count_parity<Test>(g, fr, faces, inside_mask, closed_mask);
    }
  }
  return {};
}

// --- images -----------------------------------------------------------------------------------

struct ImageDiff {
  std::uint64_t pixels = 0, off = 0, nonfinite = 0, differ = 0;
  double max_off = 0.0;
};

ImageDiff compare(const Image& img, const Image& ref) {
  ImageDiff d;
  d.pixels = img.pixels.size();
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    const glm::vec4 &a = img.pixels[i], &b = ref.pixels[i];
    bool finite = true, differ = false;
    double worst = 0.0;
    for (int c = 0; c < 4; ++c) {
      finite = finite && std::isfinite(a[c]);
      differ = differ || std::memcmp(&a[c], &b[c], sizeof(float)) != 0;
      worst = std::max(worst, std::abs(double(a[c]) - double(b[c])));
    }
    if (!finite) {
      ++d.nonfinite;
      continue;
    }
    d.differ += differ;
    d.off += worst * 255.0 > 2.0;
    d.max_off = std::max(d.max_off, worst * 255.0);
  }
  return d;
}

std::uint64_t differing(const Image& a, const Image& b) {
  const ImageDiff d = compare(a, b);
  return d.differ + d.nonfinite;
}

const char* test_name(IntersectTest t) { return to_string(t); }

}  // namespace

Result<std::vector<StabilityRow>> run_stability(const StabilityOptions& options) {
  std::vector<StabilityRow> rows;
  for (const Case& c : make_cases(options.quick)) {
    if (!options.only_case.empty() && c.name != options.only_case) continue;
    RenderSettings ref_settings = c.reference_settings ? *c.reference_settings : c.settings;
    ref_settings.method = SurfaceMethod::brute;
    ref_settings.intersect = IntersectTest::watertight;
    ref_settings.threads = options.threads;
    Image reference;
    if (auto st = render(c.reference_scene ? *c.reference_scene : c.scene, c.camera, ref_settings, reference); !st)
      return Error{c.name + " (" + c.variant + "): reference: " + st.error()};

    // Parity: the frame's rays, and which closed meshes contain each one's start.
    const PreparedFaces faces = prepare_faces(c.scene.meshes);
    const FrameRays fr = frame_rays(c.scene, c.camera);
    std::uint32_t closed_mask = 0;
    std::vector<std::vector<glm::dvec3>> world(c.scene.meshes.size());
    for (std::size_t m = 0; m < c.scene.meshes.size() && m < 32; ++m) {
      if (open_edge_count(c.scene.meshes[m]) == 0) closed_mask |= 1u << m;
      world[m] = c.scene.meshes[m].world_vertices();
    }
    std::vector<std::uint32_t> inside_mask(fr.rays.size(), 0);
    if (closed_mask)
      for (std::size_t i = 0; i < fr.rays.size(); ++i) {
        const Ray ray = fr.view.pixel_ray(fr.pixels[i].x, fr.pixels[i].y);
        const glm::dvec3 start = ray.origin + ray.t_min * ray.dir;
        for (std::size_t m = 0; m < world.size(); ++m)
          if ((closed_mask >> m) & 1u)
            inside_mask[i] |= std::uint32_t(inside_closed(world[m], c.scene.meshes[m].triangles, start)) << m;
      }

    for (IntersectTest test : {IntersectTest::badouel, IntersectTest::watertight}) {
      Image brute_image;
      for (SurfaceMethod method : {SurfaceMethod::brute, SurfaceMethod::rects, SurfaceMethod::grid}) {
        RenderSettings s = c.settings;
        s.method = method;
        s.intersect = test;
        s.threads = options.threads;
        Image img, one;
        if (auto st = render(c.scene, c.camera, s, img); !st)
          return Error{c.name + " (" + c.variant + "): " + st.error()};
        s.threads = 1;
        if (auto st = render(c.scene, c.camera, s, one); !st)
          return Error{c.name + " (" + c.variant + "): " + st.error()};
        if (method == SurfaceMethod::brute) brute_image = img;
        StabilityRow row;
        row.case_name = c.name;
        row.variant = c.variant;
        row.test = test;
        row.method = method;
        const ImageDiff d = compare(img, reference);
        row.pixels = d.pixels;
        row.off_pixels = d.off;
        row.max_off_255 = d.max_off;
        row.nonfinite_pixels = d.nonfinite;
        row.differ_from_brute = differing(img, brute_image);
        row.differ_across_threads = differing(img, one);
        if (closed_mask && faces.size() > 0) {
          const Parity p = test == IntersectTest::watertight
                               ? parity_with<IntersectTest::watertight>(method, fr, faces, inside_mask, closed_mask)
                               : parity_with<IntersectTest::badouel>(method, fr, faces, inside_mask, closed_mask);
          row.rays = p.rays;
          row.odd_rays = p.odd;
          row.hits_dropped = p.dropped;
        }
        rows.push_back(row);
      }
    }
    if (options.progress) {
      std::ostringstream o;
      o << c.name << ": " << c.variant;
      options.progress(o.str());
    }
  }
  return rows;
}

std::string stability_table(const std::vector<StabilityRow>& rows) {
  std::ostringstream o;
  o << "case | variant | test | rays | odd-parity rays b/r/g | off >2/255 px b/r/g (max /255) | NaN/Inf px | "
       "differ from brute r/g | differ 1 vs N threads b/r/g\n";
  for (std::size_t i = 0; i + 2 < rows.size(); i += 3) {
    const StabilityRow &b = rows[i], &r = rows[i + 1], &g = rows[i + 2];
    const double worst = std::max({b.max_off_255, r.max_off_255, g.max_off_255});
    o << b.case_name << " | " << b.variant << " | " << test_name(b.test) << " | ";
    if (b.rays) o << b.rays << " | " << b.odd_rays << "/" << r.odd_rays << "/" << g.odd_rays;
    else o << "- | -";
    o.precision(3);
    o << " | " << b.off_pixels << "/" << r.off_pixels << "/" << g.off_pixels << " (" << worst << ") | "
      << b.nonfinite_pixels + r.nonfinite_pixels + g.nonfinite_pixels << " | " << r.differ_from_brute << "/"
      << g.differ_from_brute << " | " << b.differ_across_threads << "/" << r.differ_across_threads << "/"
      << g.differ_across_threads << "\n";
  }
  return o.str();
}

std::string stability_json(const std::vector<StabilityRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows)
    out.push_back({{"case", r.case_name},
                   {"variant", r.variant},
                   {"test", to_string(r.test)},
                   {"method", to_string(r.method)},
                   {"parity_rays", r.rays},
                   {"odd_parity_rays", r.odd_rays},
                   {"hits_dropped", r.hits_dropped},
                   {"pixels", r.pixels},
                   {"off_pixels", r.off_pixels},
                   {"max_off_255", r.max_off_255},
                   {"nonfinite_pixels", r.nonfinite_pixels},
                   {"differ_from_brute", r.differ_from_brute},
                   {"differ_across_threads", r.differ_across_threads}});
  nlohmann::json doc = {{"rows", out}, {"targets", stability_verdict(rows)}};
  return doc.dump(1);
}

std::vector<std::string> stability_verdict(const std::vector<StabilityRow>& rows) {
  std::vector<std::string> nonfinite, odd, methods;
  for (const auto& r : rows) {
    const std::string where = r.case_name + " (" + r.variant + ", " + to_string(r.test) + ", " + to_string(r.method) + ")";
    if (r.nonfinite_pixels) nonfinite.push_back(where);
    if (r.test == IntersectTest::watertight && r.odd_rays) odd.push_back(where);
    if (r.differ_from_brute || r.differ_across_threads) methods.push_back(where);
  }
  auto line = [](const std::string& target, const std::vector<std::string>& misses) {
    if (misses.empty()) return target + ": met";
    std::string s = target + ": MISSED in " + std::to_string(misses.size()) + " runs, e.g. " + misses.front();
    return s;
  };
  return {line("0 NaN/Inf pixels in every case", nonfinite),
          line("0 odd-parity rays with the watertight test in every case", odd),
          line("methods and thread counts bitwise identical in every case", methods)};
}

}  // namespace rvx
