#pragma once
// Camera parameters (what a user sets) and the View they give for a scene (what rays use).
//
// Orientation in patient LPS: azimuth 0, elevation 0 is the anterior view (looking toward +y,
// posterior; superior +z up; the patient's left, +x, on the image's right). Azimuth turns the
// camera about the superior axis (90: the camera at the patient's right, looking toward +x);
// positive elevation raises the camera toward superior. Pixel (x, y) has its centre at
// (x + 0.5, y + 0.5); row 0 is the top of the image.
#include <glm/glm.hpp>

#include <optional>
#include <string>

#include "scene/result.h"

namespace rvx {

enum class Projection { parallel, perspective };

struct Camera {
  Projection projection = Projection::parallel;
  int width = 512;
  int height = 512;
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  double zoom = 1.0;     // 1: the scene's bounding sphere fills the shorter image side
  double fov_deg = 30.0;  // perspective only: full vertical/shorter-side field of view
  // Moves the camera across its image plane: the scene appears shifted by (right, up) mm at its
  // centre, (0, 0) keeping the scene centre in the image centre.
  glm::dvec2 pan_mm{0.0, 0.0};
  // What is wrong with the camera, naming the field; nullopt when it can be used.
  std::optional<Error> validate() const;
  bool operator==(const Camera&) const = default;
};

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 dir;  // unit length: t is in mm
  double t_min = 0.0;
};

struct View {
  Projection projection = Projection::parallel;
  int width = 0, height = 0;
  glm::dvec3 center{0.0};  // scene centre
  double radius_mm = 1.0;  // scene bounding-sphere radius
  glm::dvec3 eye{0.0};     // perspective: centre of projection; parallel: centre of ray plane
  glm::dvec3 forward{0.0, 1.0, 0.0}, right{1.0, 0.0, 0.0}, up{0.0, 0.0, 1.0};
  double pixel_size_mm = 1.0;  // parallel: ray spacing
  double focal_px = 1.0;       // perspective: distance of the image plane in pixels
  double near_mm = 0.0;        // perspective: nothing nearer than this depth is seen

  // Ray through the continuous pixel position (px, py).
  Ray ray(double px, double py) const;
  Ray pixel_ray(int x, int y) const { return ray(x + 0.5, y + 0.5); }
  // (px, py, depth along forward) of a world point; px/py are meaningful only for depth > near.
  glm::dvec3 project(const glm::dvec3& world) const;
};

View make_view(const Camera& camera, const glm::dvec3& scene_center, double scene_radius_mm);

}  // namespace rvx
