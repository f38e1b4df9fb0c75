#include "io/scene_loader.h"

#include <filesystem>
#include <tuple>

#include "io/file_types.h"
#include "io/label_table_io.h"
#include "io/label_volume_io.h"
#include "io/mesh_io.h"
#include "io/rt_scene.h"
#include "io/transfer_function_io.h"
#include "io/volume_io.h"
#include "scene/demo_scene.h"

namespace rvx {

Result<SceneDescription> describe_request(const SceneRequest& request) {
  SceneDescription d;
  d.demo = request.demo;
  d.volume_path = request.volume_path;
  d.series_uid = request.series_uid;
  d.strict_spacing = request.strict_spacing;
  d.classification.source = request.transfer_function_path;
  d.classification.window = request.window;
  d.classification.level = request.level;
  d.labels.path = request.labels_path;
  d.labels.table_path = request.label_table_path;
  if (request.demo)
    for (std::size_t i = 0; i < make_demo_meshes().size(); ++i) {
      SceneObject o;
      o.shape = SceneObject::Shape::demo;
      o.demo_index = int(i);
      d.objects.push_back(o);
    }
  for (const auto& m : request.meshes) {
    SceneObject o;
    o.path = m.path;
    o.color = m.color;
    o.opacity = m.opacity;
    if (!m.transform.empty()) {
      auto placement = parse_mesh_placement(m.transform);
      if (!placement) return Error{m.path + ": " + placement.error(), "meshes.transform"};
      o.placement = *placement;
    }
    d.objects.push_back(std::move(o));
  }
  if (request.background) d.background = *request.background;
  d.radiotherapy = request.radiotherapy;
  return d;
}

Result<Volume> load_volume(const SceneDescription& d, const LoadControl* control) {
  if (d.volume_path.empty() && !d.series_uid.empty())
    return field_error("series_uid", "'" + d.series_uid + "' needs a DICOM folder in volume_path");
  if (!d.volume_path.empty()) {
    auto volume = read_volume(d.volume_path, d.series_uid, control, DicomOptions{d.strict_spacing});
    if (!volume) return Error{volume.error(), "volume_path"};
    return volume;
  }
  if (d.demo) return std::move(*make_demo_scene().volume);
  return Error{"volume_path: no volume named"};
}

ClassificationDefaults classification_defaults(const Volume* volume, bool demo, bool volume_from_file) {
  ClassificationDefaults d;
  if (volume) std::tie(d.lo, d.hi) = volume->value_range();
  if (volume && volume_from_file) {
    d.automatic = default_transfer_function(*volume);
    d.automatic_is_default = true;
  } else if (demo) {
    d.automatic = make_demo_transfer_function();
  }
  return d;
}

Result<TransferFunction> resolve_classification(ClassificationChoice& choice, const ClassificationDefaults& defaults) {
  const double lo = defaults.lo, hi = defaults.hi;
  TransferFunction tf;
  bool automatic = false;
  if (choice.table) {
    tf = *choice.table;
  } else if (!choice.source.empty()) {
    if (auto preset = preset_transfer_function(choice.source, lo, hi)) {
      tf = *preset;
    } else {
      auto read = read_transfer_function(choice.source);
      if (!read) {
        // A bare word is more likely a mistyped preset than a missing file.
        const std::string& name = choice.source;
        if (name.find('.') == std::string::npos && name.find('/') == std::string::npos) {
          std::string known;
          for (const auto& p : preset_names()) known += (known.empty() ? "" : ", ") + p;
          return field_error("transfer_function_path", "'" + name + "' is neither a preset (" + known + ") nor a file");
        }
        return Error{read.error(), "transfer_function_path"};
      }
      tf = std::move(read.value());
    }
  } else if (defaults.automatic) {
    tf = *defaults.automatic;
    automatic = defaults.automatic_is_default;
  }
  if (choice.window || choice.level) {
    if (automatic)
      tf = greyscale_ramp(choice.window.value_or(hi - lo), choice.level.value_or(0.5 * (lo + hi)));
    else
      tf = apply_window_level(tf, choice.window, choice.level);
    // Extreme values can push the stretched table's points out of range: name the fields.
    if (auto why = tf.validate(); !why.empty())
      return field_error(choice.window ? "window" : "level",
                         "the window/level give an unusable classification table (" + why + ")");
  }
  choice.table = tf;
  choice.window.reset();
  choice.level.reset();
  return tf;
}

Result<LabelVolume> load_labels(LabelsChoice& choice, const VolumeGeometry& grid, double lo, double hi) {
  auto labels = read_label_volume(choice.path);
  if (!labels) return Error{labels.error(), "labels_path"};
  LabelVolume on_grid = resample_labels(*labels, grid);
  if (choice.table) {
    on_grid.table = *choice.table;
    return on_grid;
  }
  std::string table_path = choice.table_path;
  if (table_path.empty()) {
    // mricron atlases ship "<atlas>.nii.txt" beside "<atlas>.nii.gz": use it when present.
    std::string base = choice.path;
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
  choice.table = on_grid.table;
  return on_grid;
}

Result<TriangleMesh> load_object(SceneObject& object) {
  TriangleMesh mesh;
  switch (object.shape) {
    case SceneObject::Shape::file: {
      auto read = read_mesh_file(object.path);
      if (!read) return Error{read.error(), "meshes.path"};
      mesh = std::move(read.value());
      if (mesh.name.empty()) mesh.name = std::filesystem::path(object.path).stem().string();
      break;
    }
    case SceneObject::Shape::sphere:
      mesh = make_sphere_object(object.radius_mm);
      break;
    case SceneObject::Shape::demo: {
      auto meshes = make_demo_meshes();
      if (object.demo_index < 0 || std::size_t(object.demo_index) >= meshes.size())
        return Error{"demo mesh " + std::to_string(object.demo_index) + ": the demo has " +
                     std::to_string(meshes.size()) + " mesh(es)"};
      mesh = std::move(meshes[std::size_t(object.demo_index)]);
      break;
    }
  }
  if (object.name.empty()) object.name = mesh.name;
  if (!object.color) object.color = glm::vec3(mesh.rgba);
  if (!object.opacity) object.opacity = mesh.rgba.a;
  return mesh;
}

Result<LoadedScene> load_scene(SceneDescription& description, const LoadControl* control) {
  if (auto why = description.validate(); !why.empty()) return Error{why};
  SceneDescription d = description;
  LoadedScene out;
  if (!d.volume_path.empty() || d.demo || !d.series_uid.empty()) {
    auto volume = load_volume(d, control);
    if (!volume) return Error{volume.error_value()};
    out.scene.volume = std::move(volume.value());
  }
  const Volume* volume = out.scene.volume ? &*out.scene.volume : nullptr;
  auto tf = resolve_classification(d.classification, classification_defaults(volume, d.demo, !d.volume_path.empty()));
  if (!tf) return Error{tf.error_value()};
  if (!d.labels.path.empty()) {
    if (!volume) return field_error("labels_path", "a label volume needs an intensity volume (volume_path)");
    const auto [lo, hi] = volume->value_range();
    auto labels = load_labels(d.labels, volume->geometry, lo, hi);
    if (!labels) return Error{labels.error_value()};
    out.scene.labels = std::move(labels.value());
  } else if (!d.labels.table_path.empty()) {
    return field_error("label_table_path", "needs a label volume (labels_path)");
  }
  for (auto& o : d.objects) {
    auto mesh = load_object(o);
    if (!mesh) return Error{mesh.error_value()};
    out.objects.push_back(std::move(mesh.value()));
  }
  compose_scene(d, out.objects, out.scene);
  if (!d.radiotherapy.empty()) {
    const std::size_t placed = out.scene.meshes.size();
    if (auto st = add_radiotherapy(out.scene, d.radiotherapy); !st) return st.error_value();
    for (std::size_t i = placed; i < out.scene.meshes.size(); ++i)
      if (out.scene.meshes[i].beam < 0) out.rt_meshes.push_back(out.scene.meshes[i]);
    out.beams = out.scene.beams;
  }
  if (auto why = out.scene.validate(); !why.empty()) return Error{why};
  description = std::move(d);
  return out;
}

Result<Scene> load_scene(const SceneRequest& request, const LoadControl* control) {
  auto description = describe_request(request);
  if (!description) return Error{description.error_value()};
  auto loaded = load_scene(*description, control);
  if (!loaded) return Error{loaded.error_value()};
  return std::move(loaded->scene);
}

}  // namespace rvx
