// One RT Structure Set: DCMTK's parse and dcmrt's IOD read, our ROI and contour checks, then the
// ROI selection and the rasterisation of the selected ROIs onto a 32 x 32 x 16 grid over their
// contours' bounding box (as a CT around them would be; contours off its slice planes are refused).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fuzz_support.h"
#include "io/rt_struct.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rvx::fuzz::write_scratch("struct.dcm", data, size);
  auto set = rvx::read_rt_struct(path);
  if (!set) return 0;
  auto rois = rvx::select_rois(*set, "", path);
  if (!rois) return 0;
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& roi : *rois)
    for (const auto& contour : roi.contours)
      for (const auto& p : contour) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
  rvx::VolumeGeometry grid;
  grid.dims = {32, 32, 16};
  for (int a = 0; a < 3; ++a) {
    const double extent = hi[a] - lo[a];
    if (!std::isfinite(extent)) return 0;  // the reader refuses non-finite points; a span can still overflow
    grid.spacing_mm[a] = std::max(extent / (grid.dims[a] - 1), 0.1);
  }
  grid.origin_mm = lo;
  (void)rvx::rasterize_rois(*rois, grid);
  return 0;
}
