#pragma once
// Regions of interest of a radiotherapy structure set (targets, organs at risk) as closed planar
// contours in patient LPS, and their rasterisation onto a volume's grid.
//
// Rasterisation: each contour is placed on the slice its plane lies in (by its position along
// the grid's slice axis, so contours between slices go to the nearest one). An ROI whose contours
// are further apart than the slices fills every slice up to half its contour spacing from a
// contour plane with that plane's contours; gaps of more than that stay empty. In a slice a voxel
// belongs to the ROI when its centre is inside an odd number of the plane's contours (even-odd:
// a contour inside another is a hole), with centres on a left edge in and on a right edge out.
#include <glm/glm.hpp>

#include <string>
#include <vector>

#include "scene/label_volume.h"
#include "scene/result.h"
#include "scene/volume.h"

namespace rvx {

struct Roi {
  int number = 0;
  std::string name;
  glm::vec3 color{1.f, 0.f, 0.f};  // 0..1 (ROIDisplayColor)
  std::string interpreted_type;     // PTV, CTV, GTV, ORGAN, EXTERNAL, ... (may be empty)
  std::string frame_of_reference_uid;
  std::vector<std::vector<glm::dvec3>> contours;  // closed planar polygons, LPS mm
  std::size_t point_contours = 0;                 // POINT / open contours, not drawn

  bool is_target() const { return interpreted_type == "PTV" || interpreted_type == "CTV" || interpreted_type == "GTV"; }
};

struct StructureSet {
  std::string label;
  std::string frame_of_reference_uid;
  std::vector<Roi> rois;
};

// Voxels of one ROI on `grid`, as runs [i0, i1) of row (j, k).
struct RoiRun {
  int j, k, i0, i1;
};
// Fails when a contour does not lie in one slice plane of the grid (names the ROI and contour).
Result<std::vector<RoiRun>> rasterize_roi(const Roi& roi, const VolumeGeometry& grid);

// A label volume on `grid` holding `rois` as labels 1..n in their order. Where ROIs overlap the
// one with fewer voxels wins (a target stays visible inside the organ around it). Label 0 uses
// the scene's classification; targets get an opaque colour, other ROIs a translucent one.
Result<LabelVolume> rasterize_rois(const std::vector<Roi>& rois, const VolumeGeometry& grid);

}  // namespace rvx
