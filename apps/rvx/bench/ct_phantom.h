#pragma once
// A generated head CT with the thin shells of a real one, for the speed-accuracy chart: scalp
// over a fat layer, a skull of two cortical tables (1.5-2 mm, ~1,700 HU) around the diploe,
// CSF, grey and white matter, ventricles, an air-filled frontal sinus, a small calcification,
// and a 2 mm plastic head holder (250 HU) under the occiput, with partial-volume edges and
// scanner-like noise (deterministic). Values in HU, int16, on a 0.9 mm grid by default;
// classified with the ct-bone table, which shows the skull's tables and the thin holder.
#include "scene/scene.h"

namespace rvx {

Scene make_head_ct_phantom(double spacing_mm = 0.9);

// The same head on a scanner's grid, for clinical sizes (512 x 512 x 140 ... 600 slices): axial
// slices (rows along +x, columns along +y), centred in the plane, the top slice just above the
// vertex, and the hollow couch top under the holder (the patient lies supine: posterior is +y).
struct ClinicalCtOptions {
  glm::ivec3 dims{512, 512, 300};
  glm::dvec3 spacing_mm{0.45, 0.45, 0.6};
};
Volume make_clinical_head_ct(const ClinicalCtOptions& options = {});

}  // namespace rvx
