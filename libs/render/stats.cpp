#include "render/stats.h"

#include <sstream>

namespace rvx {

std::string RenderStats::to_json() const {
  std::ostringstream o;
  o.precision(6);
  o << std::fixed;
  o << "{\n";
  auto u = [&](const char* k, std::uint64_t v) { o << "  \"" << k << "\": " << v << ",\n"; };
  auto d = [&](const char* k, double v) { o << "  \"" << k << "\": " << v << ",\n"; };
  auto s = [&](const char* k, const std::string& v) {
    o << "  \"" << k << "\": \"";
    for (char c : v) {
      if (c == '"' || c == '\\') o << '\\' << c;
      else if (static_cast<unsigned char>(c) < 0x20) o << ' ';
      else o << c;
    }
    o << "\",\n";
  };
  u("width", width);
  u("height", height);
  s("method", method);
  s("intersect", intersect);
  s("classify", classify);
  o << "  \"jitter\": " << (jitter ? "true" : "false") << ",\n";
  u("threads", std::uint64_t(threads));
  d("step_mm", step_mm);
  u("faces", faces);
  u("beams", beams);
  u("beam_faces", beam_faces);
  u("beams_highlighted", beams_highlighted);
  s("plan_label", plan_label);
  s("treatment_machine", treatment_machine);
  u("cells", cells);
  u("rays", rays);
  u("rays_skipped", rays_skipped);
  u("rays_interpolated", rays_interpolated);
  u("samples", samples);
  u("samples_skipped", samples_skipped);
  u("rays_terminated_early", rays_terminated_early);
  u("pixel_rect_tests", pixel_rect_tests);
  u("ray_face_tests", ray_face_tests);
  u("intercepted_faces", intercepted_faces);
  u("hits_dropped", hits_dropped);
  d("preprocess_ms", preprocess_ms);
  d("faces_prepare_ms", faces_prepare_ms);
  d("bricks_ms", bricks_ms);
  d("occupancy_ms", occupancy_ms);
  d("lut_ms", lut_ms);
  d("surface_prepare_ms", surface_prepare_ms);
  d("occupied_depth_ms", occupied_depth_ms);
  d("geometry_ms", geometry_ms);
  o << "  \"render_ms\": " << render_ms << "\n}\n";
  return o.str();
}

}  // namespace rvx
