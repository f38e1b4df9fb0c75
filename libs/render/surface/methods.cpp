#include "render/surface/methods.h"

namespace rvx {

const char* to_string(SurfaceMethod method) {
  switch (method) {
    case SurfaceMethod::brute: return "brute";
    case SurfaceMethod::rects: return "rects";
    case SurfaceMethod::grid: return "grid";
  }
  return "?";
}

const char* to_string(IntersectTest test) {
  return test == IntersectTest::badouel ? "badouel" : "watertight";
}

}  // namespace rvx
