#include "io/scene_loader.h"

#include <filesystem>

#include "io/atomic_file.h"
#include "io/file_types.h"
#include "io/label_table_io.h"
#include "io/label_volume_io.h"
#include "io/mesh_io.h"
#include "io/rt_scene.h"
#include "io/transfer_function_io.h"
#include "io/volume_io.h"
#include "scene/demo_scene.h"

namespace rvx {

Result<Scene> load_scene(const SceneRequest& request, const LoadControl* control) {
  Scene scene;
  // Whether the table in effect is the automatic one (window/level then builds a greyscale ramp).
  bool automatic_table = false;
  if (request.demo) scene = make_demo_scene();
  if (request.volume_path.empty() && !request.series_uid.empty())
    return field_error("series_uid", "'" + request.series_uid + "' needs a DICOM folder in volume_path");
  if (!request.volume_path.empty()) {
    auto volume = read_volume(request.volume_path, request.series_uid, control, DicomOptions{request.strict_spacing});
    if (!volume) return Error{volume.error(), "volume_path"};
    scene.volume = std::move(volume.value());
    const auto [lo, hi] = scene.volume->value_range();
    scene.transfer_function = default_transfer_function(lo, hi, scene.volume->modality);
    automatic_table = true;
  }
  const auto [lo, hi] = scene.volume ? scene.volume->value_range() : std::pair<double, double>{0.0, 1.0};
  if (!request.transfer_function_path.empty()) {
    if (auto preset = preset_transfer_function(request.transfer_function_path, lo, hi)) {
      scene.transfer_function = *preset;
    } else {
      auto tf = read_transfer_function(request.transfer_function_path);
      if (!tf) {
        // A bare word is more likely a mistyped preset than a missing file.
        const std::string& name = request.transfer_function_path;
        if (name.find('.') == std::string::npos && name.find('/') == std::string::npos) {
          std::string known;
          for (const auto& p : preset_names()) known += (known.empty() ? "" : ", ") + p;
          return field_error("transfer_function_path", "'" + name + "' is neither a preset (" + known + ") nor a file");
        }
        return Error{tf.error(), "transfer_function_path"};
      }
      scene.transfer_function = std::move(tf.value());
    }
    automatic_table = false;
  }
  if (request.window || request.level) {
    if (automatic_table)
      scene.transfer_function = greyscale_ramp(request.window.value_or(hi - lo),
                                               request.level.value_or(0.5 * (lo + hi)));
    else
      scene.transfer_function = apply_window_level(scene.transfer_function, request.window, request.level);
    // Extreme values can push the stretched table's points out of range: name the fields.
    if (auto why = scene.transfer_function.validate(); !why.empty())
      return field_error(request.window ? "window" : "level", "the window/level give an unusable classification table (" + why + ")");
  }
  if (!request.labels_path.empty()) {
    if (!scene.volume) return field_error("labels_path", "a label volume needs an intensity volume (volume_path)");
    auto labels = read_label_volume(request.labels_path);
    if (!labels) return Error{labels.error(), "labels_path"};
    LabelVolume on_grid = resample_labels(*labels, scene.volume->geometry);
    std::string table_path = request.label_table_path;
    if (table_path.empty()) {
      // mricron atlases ship "<atlas>.nii.txt" beside "<atlas>.nii.gz": use it when present.
      std::string base = request.labels_path;
      if (file_extension(base) == "nii.gz") base.resize(base.size() - 3);
      std::error_code ec;
      if (std::filesystem::exists(base + ".txt", ec)) table_path = base + ".txt";
    }
    if (!table_path.empty()) {
      auto table = read_label_table(table_path, lo, hi);
      if (!table) return Error{table.error(), "label_table_path"};
      on_grid.table = std::move(table.value());
    } else {
      on_grid.table = default_label_table(on_grid.values_present());
    }
    scene.labels = std::move(on_grid);
  } else if (!request.label_table_path.empty()) {
    return field_error("label_table_path", "needs a label volume (labels_path)");
  }
  for (const auto& m : request.meshes) {
    auto mesh = read_mesh_file(m.path);
    if (!mesh) return Error{mesh.error(), "meshes.path"};
    if (m.color) {
      mesh->rgba.r = m.color->r;
      mesh->rgba.g = m.color->g;
      mesh->rgba.b = m.color->b;
    }
    if (m.opacity) mesh->rgba.a = *m.opacity;
    if (!m.transform.empty()) {
      auto placement = parse_mesh_transform(m.transform);
      if (!placement) return Error{m.path + ": " + placement.error(), "meshes.transform"};
      mesh->transform = *placement;
    }
    scene.meshes.push_back(std::move(mesh.value()));
  }
  if (request.background) scene.background = *request.background;
  if (auto st = add_radiotherapy(scene, request); !st) return st.error_value();
  if (auto why = scene.validate(); !why.empty()) return Error{why};
  return scene;
}

}  // namespace rvx
