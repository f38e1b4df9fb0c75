#pragma once
// Patient directions of a view: which way the image's edges point in the patient, as the letters
// radiologists read on a viewer's edges (L/R, A/P, S/I) or DICOM's Patient Orientation writes
// (L/R, A/P, H/F).
#include <glm/glm.hpp>

#include <string>

#include "scene/camera.h"

namespace rvx {

enum class DirectionLetters { viewer, dicom };  // S/I, or H/F for superior/inferior

// The directions `lps` points to, the strongest first: "L", "LA", "LAS". Components smaller than
// `minor` times the strongest are left out.
std::string patient_direction(const glm::dvec3& lps, DirectionLetters letters = DirectionLetters::viewer,
                              double minor = 0.4);

struct ViewOrientation {
  std::string right, left, top, bottom;  // the patient direction toward each image edge
};
ViewOrientation view_orientation(const Camera& camera, DirectionLetters letters = DirectionLetters::viewer);

}  // namespace rvx
