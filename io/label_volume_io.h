#pragma once
// Label volumes (segmentations) from the same files as intensity volumes (through io/volume_io),
// kept as integer labels.
#include <string>

#include "scene/label_volume.h"
#include "scene/result.h"

namespace rvx {

// Fails, naming the file, when a voxel is not an integer in 0..65535. The table is left empty.
Result<LabelVolume> read_label_volume(const std::string& path);

}  // namespace rvx
