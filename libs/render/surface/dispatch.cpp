#include "render/surface/dispatch.h"

namespace rvx {

std::uint64_t SurfaceMethodSet::prepare(SurfaceMethod method, const PreparedFaces& faces, const View& view,
                                        int cells) {
  switch (method) {
    case SurfaceMethod::brute: brute.prepare(faces); return 0;
    case SurfaceMethod::rects: rects.prepare(faces, view); return 0;
    case SurfaceMethod::grid: break;
  }
  grid.prepare(faces, view, cells);
  return grid.cell_count();
}

}  // namespace rvx
