#include "scene/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>
#include <sstream>

namespace rvx {

std::optional<Error> Camera::validate() const {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    std::ostringstream why;
    why << "must be between 1x1 and 16384x16384 (got " << width << "x" << height << ")";
    return field_error("camera.size", why.str());
  }
  if (!(zoom > 0.0) || !std::isfinite(zoom)) return field_error("zoom", "must be a positive number");
  if (!std::isfinite(azimuth_deg)) return field_error("azimuth_deg", "must be finite");
  if (!std::isfinite(elevation_deg)) return field_error("elevation_deg", "must be finite");
  if (!std::isfinite(pan_mm.x) || !std::isfinite(pan_mm.y)) return field_error("pan_mm", "must be finite");
  // Inclusive, as the command line's option check: 179 degrees is a usable (extreme) frustum.
  if (projection == Projection::perspective && !(fov_deg >= 0.5 && fov_deg <= 179.0))
    return field_error("fov_deg", "must lie between 0.5 and 179 degrees");
  return std::nullopt;
}

Ray View::ray(double px, double py) const {
  const double u = px - 0.5 * width, v = 0.5 * height - py;
  Ray r;
  if (projection == Projection::parallel) {
    r.origin = eye + right * (u * pixel_size_mm) + up * (v * pixel_size_mm);
    r.dir = forward;
    r.t_min = 0.0;
  } else {
    r.origin = eye;
    r.dir = glm::normalize(forward * focal_px + right * u + up * v);
    r.t_min = near_mm / glm::dot(r.dir, forward);
  }
  return r;
}

glm::dvec3 View::project(const glm::dvec3& world) const {
  const glm::dvec3 q = world - eye;
  const double x = glm::dot(q, right), y = glm::dot(q, up), depth = glm::dot(q, forward);
  if (projection == Projection::parallel)
    return {0.5 * width + x / pixel_size_mm, 0.5 * height - y / pixel_size_mm, depth};
  return {0.5 * width + focal_px * x / depth, 0.5 * height - focal_px * y / depth, depth};
}

View make_view(const Camera& camera, const glm::dvec3& scene_center, double scene_radius_mm) {
  View view;
  view.projection = camera.projection;
  view.width = camera.width;
  view.height = camera.height;
  view.center = scene_center;
  view.radius_mm = std::max(scene_radius_mm, 1e-3);

  // Anterior view frame, tilted by elevation about the right axis, then turned about superior.
  const double az = camera.azimuth_deg * std::numbers::pi / 180.0;
  const double el = camera.elevation_deg * std::numbers::pi / 180.0;
  const glm::dmat4 rot = glm::rotate(glm::dmat4(1.0), -az, glm::dvec3(0, 0, 1)) *
                         glm::rotate(glm::dmat4(1.0), -el, glm::dvec3(1, 0, 0));
  view.forward = glm::normalize(glm::dvec3(rot * glm::dvec4(0, 1, 0, 0)));
  view.right = glm::normalize(glm::dvec3(rot * glm::dvec4(1, 0, 0, 0)));
  view.up = glm::normalize(glm::dvec3(rot * glm::dvec4(0, 0, 1, 0)));

  const double short_side = std::min(camera.width, camera.height);
  const double r = view.radius_mm;
  if (camera.projection == Projection::parallel) {
    view.pixel_size_mm = 2.0 * r / (short_side * camera.zoom);
    view.eye = scene_center - view.forward * (2.0 * r);
  } else {
    const double half = 0.5 * camera.fov_deg * std::numbers::pi / 180.0;
    view.focal_px = 0.5 * short_side / std::tan(half);
    const double distance = r / std::sin(half) / camera.zoom;
    view.eye = scene_center - view.forward * distance;
    view.near_mm = 1e-3 * r;
  }
  // The scene moves by +pan on screen: the camera by -pan.
  if (camera.pan_mm != glm::dvec2(0.0)) view.eye -= view.right * camera.pan_mm.x + view.up * camera.pan_mm.y;
  return view;
}

}  // namespace rvx
