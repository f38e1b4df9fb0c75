#pragma once
// From a scene description (or the command line's request) to the loaded scene. One path for
// `rvx` and the application: what the description names is read here and nowhere else.
#include <optional>
#include <string>
#include <vector>

#include "io/load_control.h"
#include "scene/result.h"
#include "scene/scene.h"
#include "scene/scene_description.h"
#include "scene/scene_request.h"

namespace rvx {

// What a description's files hold: the scene (volume, label voxels; appearance from the
// description) and each object's triangles in its own frame, index for index.
struct LoadedScene {
  Scene scene;
  std::vector<TriangleMesh> objects;
  // The radiotherapy part (io/rt_scene): the beams as loaded (styles applied) and its meshes that
  // are not beam surfaces (target spheres, structure surfaces); the beams' surfaces are among
  // scene.meshes, made from `beams` by update_beam_surfaces.
  std::vector<Beam> beams;
  std::vector<TriangleMesh> rt_meshes;
};

// The description the command line's request gives: the demo's meshes and the --mesh files as
// objects (placements parsed; a matrix file is read), the classification by name. Nothing else
// is loaded.
Result<SceneDescription> describe_request(const SceneRequest& request);

// Loads what `description` names and resolves it: the classification table, the label table and
// the objects' names, colours and opacities are filled in where the description left them to the
// data, and window/level is folded into the table. On failure `description` is unchanged.
// `control` reports progress of (and can cancel) a long volume load such as a DICOM series.
Result<LoadedScene> load_scene(SceneDescription& description, const LoadControl* control = nullptr);

// The request's scene: describe_request, then load_scene.
Result<Scene> load_scene(const SceneRequest& request, const LoadControl* control = nullptr);

// The parts, for an application that changes one thing at a time (each resolves its choice as
// load_scene does; `volume` is the scene's, or null):
// the volume the description names (a file, a DICOM series, or the demo's);
Result<Volume> load_volume(const SceneDescription& description, const LoadControl* control = nullptr);
// the classification table (a preset, a file, the demo's, or the automatic one), from what the
// volume gives (kept by an application that no longer holds the voxels);
struct ClassificationDefaults {
  double lo = 0.0, hi = 1.0;  // the volume's value range: relative (MR) presets stretch onto it
  std::optional<TransferFunction> automatic;  // the table when none is named
  // The automatic table is a volume's default (not the demo's): window/level over it gives a
  // greyscale ramp instead of stretching it.
  bool automatic_is_default = false;
};
ClassificationDefaults classification_defaults(const Volume* volume, bool demo, bool volume_from_file);
Result<TransferFunction> resolve_classification(ClassificationChoice& choice, const ClassificationDefaults& defaults);
// the label volume on the grid of the intensity volume, with its table (`lo`, `hi`: the
// intensities' range, for relative presets in the table);
Result<LabelVolume> load_labels(LabelsChoice& choice, const VolumeGeometry& grid, double lo, double hi);
// an object's triangles in its own frame (a demo mesh keeps the demo's placement as its own).
Result<TriangleMesh> load_object(SceneObject& object);

}  // namespace rvx
