#pragma once
// The scene being edited: one SceneDescription (what a scene file stores) that the panels change
// and the view observes, the objects' triangles, and what is known about the loaded volume. The
// voxels are not kept here: a load hands them over once (take_pending_voxels) to the render
// controller, which owns the one copy the caster reads.
#include <QObject>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gui/volume_info.h"
#include "scene/label_volume.h"
#include "scene/mesh.h"
#include "scene/scene_description.h"
#include "scene/volume.h"

namespace rvx::gui {

// What changed, for the observers.
enum Part : unsigned {
  kCamera = 1u << 0,
  kViewport = 1u << 1,
  kClassification = 1u << 2,
  kLabels = 1u << 3,
  kObjects = 1u << 4,
  kRender = 1u << 5,
  kBackground = 1u << 6,
  kVolume = 1u << 7,  // a new volume (or labels) to hand over
  kBeams = 1u << 8,
  kAll = ~0u,
};

// Voxels on their way from a load to the renderer.
struct PendingVoxels {
  bool replace_volume = false;
  std::optional<Volume> volume;  // empty with replace_volume: no volume
  bool replace_labels = false;
  std::optional<LabelVolume> labels;
};

class SceneModel : public QObject {
  Q_OBJECT
 public:
  explicit SceneModel(QObject* parent = nullptr);

  const SceneDescription& description() const { return description_; }
  const VolumeInfo& volume_info() const { return volume_info_; }
  const LabelsInfo& labels_info() const { return labels_info_; }
  // Object i's triangles in its own frame (shared with frames in flight, never changed).
  const std::vector<std::shared_ptr<const TriangleMesh>>& geometry() const { return geometry_; }
  // The radiotherapy part as loaded from the description's plan, structures and spheres: the
  // beams (with their current look) and the meshes that are not beam surfaces.
  const std::vector<Beam>& beams() const { return beams_; }
  const std::vector<std::shared_ptr<const TriangleMesh>>& rt_geometry() const { return rt_geometry_; }
  // The scene file the scene was opened from or last saved to; empty for none.
  const std::string& file_path() const { return file_path_; }
  void set_file_path(const std::string& path);
  bool modified() const { return modified_; }
  void set_modified(bool modified);

  // Edits; each emits changed() with what it changed.
  void set_camera(const Camera& camera);  // keeps the viewport size
  void set_viewport(int width, int height);
  void set_classification(const ClassificationChoice& choice);  // choice.table must be set
  void set_classification_table(const TransferFunction& table);  // by hand: marks it edited
  void set_label_table(const LabelTable& table);
  void set_object(std::size_t index, const SceneObject& object);
  void add_object(const SceneObject& object, std::shared_ptr<const TriangleMesh> geometry);
  void remove_object(std::size_t index);
  void set_render(const RenderChoices& render);
  void set_background(const glm::vec3& background);
  // A beam's look; kept in the description (the manual beam's own style, or a style for the
  // plan's beam by number) so a saved scene restores it.
  void set_beam_style(std::size_t index, const BeamStyle& style);

  // Loads (their results, made on a background thread). A new volume clears the labels (they
  // belong to the old grid) and takes `classification` (resolved) for its table.
  void replace_volume(Volume volume, const VolumeInfo& info, const std::string& path, const std::string& series_uid,
                      bool demo, const ClassificationChoice& classification);
  void replace_labels(LabelVolume labels, const LabelsChoice& choice);
  // A whole scene (a scene file, the command line's scene): everything replaced.
  void replace_scene(std::optional<Volume> volume, std::optional<LabelVolume> labels,
                     std::vector<TriangleMesh> geometry, const SceneDescription& description, const VolumeInfo& info,
                     std::vector<Beam> beams = {}, std::vector<TriangleMesh> rt_geometry = {});

  // The voxels a load left for the renderer, once; null when none are waiting.
  std::shared_ptr<PendingVoxels> take_pending_voxels();

 Q_SIGNALS:
  void changed(unsigned parts);

 private:
  void touch(unsigned parts);

  SceneDescription description_;
  std::vector<std::shared_ptr<const TriangleMesh>> geometry_;
  std::vector<Beam> beams_;
  std::vector<std::shared_ptr<const TriangleMesh>> rt_geometry_;
  VolumeInfo volume_info_;
  LabelsInfo labels_info_;
  std::shared_ptr<PendingVoxels> pending_;
  std::string file_path_;
  bool modified_ = false;
};

}  // namespace rvx::gui
