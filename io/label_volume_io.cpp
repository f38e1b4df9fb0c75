#include "io/label_volume_io.h"

#include <cmath>

#include "io/volume_io.h"

namespace rvx {

Result<LabelVolume> read_label_volume(const std::string& path) {
  auto volume = read_volume_file(path);
  if (!volume) return Error{volume.error()};
  LabelVolume out;
  out.geometry = volume->geometry;
  std::string bad;
  std::visit(
      [&](const auto& voxels) {
        out.labels.resize(voxels.size());
        for (std::size_t i = 0; i < voxels.size(); ++i) {
          const double v = double(voxels[i]);
          if (!(v >= 0.0 && v <= 65535.0 && v == std::floor(v))) {
            bad = std::to_string(v);
            return;
          }
          out.labels[i] = Label(v);
        }
      },
      volume->voxels);
  if (!bad.empty())
    return Error{path + ": not a label volume (voxel value " + bad + " is not an integer 0..65535)"};
  return out;
}

}  // namespace rvx
