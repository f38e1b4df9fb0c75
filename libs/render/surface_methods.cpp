#include "render/surface_methods.h"

namespace rvx {

const char* to_string(SurfaceMethod method) {
  switch (method) {
    case SurfaceMethod::brute: return "brute";
    case SurfaceMethod::rects: return "rects";
    case SurfaceMethod::grid: return "grid";
  }
  return "?";
}

}  // namespace rvx
