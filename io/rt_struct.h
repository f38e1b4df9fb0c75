#pragma once
// DICOM RT Structure Set (RTSTRUCT) import through DCMTK's dcmrt: ROIs with name, number,
// display colour, interpreted type, frame of reference and closed planar contours
// (scene/structure_set.h). POINT and open contours are counted, not drawn. A file that cannot be
// read whole (truncated, missing a required sequence, a contour whose ContourData does not match
// its NumberOfContourPoints, a contour on an ROI the file does not declare) is refused with one
// message naming the file, the ROI and the attribute.
#include <string>
#include <vector>

#include "scene/result.h"
#include "scene/structure_set.h"

namespace rvx {

Result<StructureSet> read_rt_struct(const std::string& path);

// The ROIs to draw: those named in `filter` (comma-separated ROI names, case-insensitive, or
// numbers), or with an empty filter every ROI with closed contours except EXTERNAL ones (the body
// outline would cover the anatomy). A name matching no ROI, or an ROI without closed contours,
// is an error naming `path` and listing the ROIs.
Result<std::vector<Roi>> select_rois(const StructureSet& set, const std::string& filter, const std::string& path);

}  // namespace rvx
