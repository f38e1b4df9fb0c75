#include "gui/scene_model.h"

#include <algorithm>

namespace rvx::gui {

SceneModel::SceneModel(QObject* parent) : QObject(parent) {}

void SceneModel::touch(unsigned parts) {
  modified_ = true;
  Q_EMIT changed(parts);
}

void SceneModel::set_file_path(const std::string& path) { file_path_ = path; }

void SceneModel::set_modified(bool modified) { modified_ = modified; }

void SceneModel::set_camera(const Camera& camera) {
  Camera c = camera;
  c.width = description_.camera.width;
  c.height = description_.camera.height;
  description_.camera = c;
  touch(kCamera);
}

void SceneModel::set_viewport(int width, int height) {
  if (description_.camera.width == width && description_.camera.height == height) return;
  description_.camera.width = width;
  description_.camera.height = height;
  // A window resized is not an edit of the scene worth a "save changes?" question.
  Q_EMIT changed(kViewport);
}

void SceneModel::set_classification(const ClassificationChoice& choice) {
  description_.classification = choice;
  touch(kClassification);
}

void SceneModel::set_classification_table(const TransferFunction& table) {
  description_.classification.table = table;
  description_.classification.edited = true;
  touch(kClassification);
}

void SceneModel::set_label_table(const LabelTable& table) {
  description_.labels.table = table;
  touch(kLabels);
}

void SceneModel::set_object(std::size_t index, const SceneObject& object) {
  if (index >= description_.objects.size()) return;
  description_.objects[index] = object;
  touch(kObjects);
}

void SceneModel::add_object(const SceneObject& object, std::shared_ptr<const TriangleMesh> geometry) {
  description_.objects.push_back(object);
  geometry_.push_back(std::move(geometry));
  touch(kObjects);
}

void SceneModel::remove_object(std::size_t index) {
  if (index >= description_.objects.size()) return;
  description_.objects.erase(description_.objects.begin() + std::ptrdiff_t(index));
  geometry_.erase(geometry_.begin() + std::ptrdiff_t(index));
  touch(kObjects);
}

void SceneModel::set_render(const RenderChoices& render) {
  description_.render = render;
  touch(kRender);
}

void SceneModel::set_background(const glm::vec3& background) {
  description_.background = background;
  touch(kBackground);
}

void SceneModel::set_beam_style(std::size_t index, const BeamStyle& style) {
  if (index >= beams_.size()) return;
  Beam& b = beams_[index];
  if (style.color) b.color = *style.color;
  if (style.surface) b.show_surface = *style.surface;
  if (style.surface_opacity) b.surface_opacity = *style.surface_opacity;
  if (style.highlight) b.highlight = *style.highlight;
  if (style.tint_strength) b.tint_strength = *style.tint_strength;
  RadiotherapyChoice& rt = description_.radiotherapy;
  // A manual beam's own style is applied last when loading: it takes the change.
  bool manual = false;
  for (ManualBeam& m : rt.beams)
    if (b.plan_label.empty() && m.beam.number == b.number && m.beam.name == b.name) {
      m.style = style;
      manual = true;
    }
  if (!manual) {
    const std::string who = std::to_string(b.number);
    auto it = std::find_if(rt.beam_styles.begin(), rt.beam_styles.end(), [&](const auto& s) { return s.first == who; });
    if (it != rt.beam_styles.end()) it->second = style;
    else rt.beam_styles.push_back({who, style});
  }
  touch(kBeams);
}

void SceneModel::replace_volume(Volume volume, const VolumeInfo& info, const std::string& path,
                                const std::string& series_uid, bool demo, const ClassificationChoice& classification) {
  auto pending = std::make_shared<PendingVoxels>();
  pending->replace_volume = true;
  pending->volume = std::move(volume);
  pending->replace_labels = true;  // the labels belonged to the old grid
  pending_ = std::move(pending);
  volume_info_ = info;
  labels_info_ = {};
  description_.demo = demo;
  description_.volume_path = path;
  description_.series_uid = series_uid;
  description_.labels = {};
  description_.classification = classification;
  // Plans and structures belong to the old image set (its frame of reference).
  description_.radiotherapy = {};
  beams_.clear();
  rt_geometry_.clear();
  // Demo meshes need the demo scene.
  if (!demo)
    for (std::size_t i = description_.objects.size(); i-- > 0;)
      if (description_.objects[i].shape == SceneObject::Shape::demo) {
        description_.objects.erase(description_.objects.begin() + std::ptrdiff_t(i));
        geometry_.erase(geometry_.begin() + std::ptrdiff_t(i));
      }
  touch(kVolume | kClassification | kLabels | kObjects | kBeams);
}

void SceneModel::replace_labels(LabelVolume labels, const LabelsChoice& choice) {
  labels_info_ = measure_labels(labels);
  if (!pending_) pending_ = std::make_shared<PendingVoxels>();
  pending_->replace_labels = true;
  pending_->labels = std::move(labels);
  description_.labels = choice;
  touch(kVolume | kLabels);
}

void SceneModel::replace_scene(std::optional<Volume> volume, std::optional<LabelVolume> labels,
                               std::vector<TriangleMesh> geometry, const SceneDescription& description,
                               const VolumeInfo& info, std::vector<Beam> beams,
                               std::vector<TriangleMesh> rt_geometry) {
  auto pending = std::make_shared<PendingVoxels>();
  pending->replace_volume = true;
  pending->volume = std::move(volume);
  pending->replace_labels = true;
  labels_info_ = labels ? measure_labels(*labels) : LabelsInfo{};
  pending->labels = std::move(labels);
  pending_ = std::move(pending);
  geometry_.clear();
  for (auto& g : geometry) geometry_.push_back(std::make_shared<const TriangleMesh>(std::move(g)));
  beams_ = std::move(beams);
  rt_geometry_.clear();
  for (auto& g : rt_geometry) rt_geometry_.push_back(std::make_shared<const TriangleMesh>(std::move(g)));
  volume_info_ = info;
  description_ = description;
  modified_ = false;
  Q_EMIT changed(kAll);
}

std::shared_ptr<PendingVoxels> SceneModel::take_pending_voxels() { return std::move(pending_); }

}  // namespace rvx::gui
