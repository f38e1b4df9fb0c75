#pragma once
// The radiotherapy part of a scene: target spheres, RT Structure Set ROIs (labels on the
// volume's grid or surfaces), RT Plan and manual beams with their surfaces. Called by
// load_scene once the volume and meshes are in place.
//
// Refused (the message names the file or the beam and the problem): a plan or structure set
// whose frame of reference differs from the volume's (it belongs to another image set: drawing
// it would misplace it), an isocentre more than kMaxIsocentreOutsideMm outside the volume and
// meshes, a beam that does not reach them, structures without a volume, structures as labels on
// a volume that has a label volume already.
#include "scene/result.h"
#include "scene/scene.h"
#include "scene/scene_request.h"

namespace rvx {

inline constexpr double kMaxIsocentreOutsideMm = 1000.0;

Status add_radiotherapy(Scene& scene, const RadiotherapyChoice& rt);

}  // namespace rvx
