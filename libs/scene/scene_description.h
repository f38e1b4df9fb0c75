#pragma once
// The scene as a user composes it, and as a scene file stores it: where the data come from and
// every choice made about them — the classification, the labels' appearance, the objects and
// their placement, the camera and viewport, the render settings, the background. The loaded data
// (voxels, label voxels, mesh vertices) are not here: io/scene_loader loads them from this, and
// compose_scene() turns the choices into the Scene the caster reads, so the command line and the
// application render one description the same way.
//
// A description may be partly resolved: a classification given by name (a preset or a file) or
// objects without a colour get their table and colours when loaded (io/scene_loader fills them
// in), so that a saved scene renders the same even if presets or default colours change later.
#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

#include "scene/camera.h"
#include "scene/classification.h"
#include "scene/label_volume.h"
#include "scene/mesh.h"
#include "scene/scene.h"
#include "scene/scene_request.h"

namespace rvx {

// The scene file format's version that this build reads and writes.
inline constexpr int kSceneFileVersion = 1;

struct ClassificationChoice {
  // Where the table comes from: a preset name, a table file, or empty for the automatic table
  // (the demo's own, or default_transfer_function of the volume).
  std::string source;
  std::optional<double> window, level;  // stretch the source table (see apply_window_level)
  // The table itself. When set it is used as it is and `source` only names it.
  std::optional<TransferFunction> table;
  bool edited = false;  // changed by hand since it came from `source`

  // What reports call it: the preset or file name, "automatic", with " (edited)" when changed.
  std::string display_name() const;
  bool operator==(const ClassificationChoice&) const = default;
};

struct LabelsChoice {
  std::string path;        // label volume; empty: none
  std::string table_path;  // label table file; empty: the atlas .txt beside the volume, or a default
  std::optional<LabelTable> table;  // the table itself, as edited; used as it is when set
  bool operator==(const LabelsChoice&) const = default;
};

// A mesh, a sphere or one of the demo's meshes, placed in patient space.
struct SceneObject {
  enum class Shape { file, sphere, demo };
  Shape shape = Shape::file;
  std::string path;        // file: OFF, OBJ, STL or PLY
  double radius_mm = 10.0;  // sphere (centred on the placement's translation)
  int demo_index = 0;      // demo: which of make_demo_meshes()
  std::string name;        // empty: the file's stem, "sphere", the demo mesh's (resolved when loaded)
  std::optional<glm::vec3> color;  // 0..1; nullopt: the source's own (resolved when loaded)
  std::optional<float> opacity;    // 0..1
  bool visible = true;
  MeshPlacement placement;

  bool operator==(const SceneObject&) const = default;
};

// Render settings as a description stores them: the caster's RenderSettings without its run-time
// hooks. Method and intersection test by their option names ("brute", "rects", "grid";
// "badouel", "watertight"); libs/cli turns them into RenderSettings and checks them.
struct RenderChoices {
  std::string method = "grid";
  std::string intersect = "badouel";
  int cells = 0;
  double step_mm = 0.0;
  double ert_threshold = 0.99;
  bool opacity_correction = true;
  bool empty_space_skipping = true;
  bool shading = false;
  std::string classify = "auto";  // "auto", "point", "preintegrated", "adaptive"
  // Image-space refinement (RenderSettings::refine_px, refine_tolerance_levels; the same defaults).
  int refine_px = 0;  // 0: off; 2 or 4: block side in pixels
  double refine_tolerance_levels = 3.0;
  bool operator==(const RenderChoices&) const = default;
};

struct SceneDescription {
  bool demo = false;         // the embedded demo volume (and its objects, demo-shaped)
  std::string volume_path;   // DICOM folder or file, NIfTI, MetaImage; empty: none (or demo)
  std::string series_uid;    // the DICOM series or stack ("UID#n"); empty: the only one
  bool strict_spacing = false;  // refuse variable DICOM slice spacing instead of resampling it
  ClassificationChoice classification;
  LabelsChoice labels;
  std::vector<SceneObject> objects;
  RadiotherapyChoice radiotherapy;
  Camera camera;             // its width and height are the viewport size
  RenderChoices render;
  glm::vec3 background{0.f};

  // What is wrong, naming the field ("objects[2].opacity: ..."); empty when usable.
  std::string validate() const;
  bool operator==(const SceneDescription&) const = default;
};

// One line on what the image shows and how it was made, for a report or a derived DICOM
// series: "RenderVox hybrid volume and surface ray casting; volume ch2.nii.gz; classification
// mr-brain; 2 objects; parallel projection, azimuth 30, elevation 10 deg".
std::string rendering_summary(const SceneDescription& description);

// The triangles of an object in its own frame (before the placement): a sphere's from
// make_sphere; files and demo meshes come from their loader.
TriangleMesh make_sphere_object(double radius_mm);

// The Scene's appearance from the description: classification table, label table, background,
// and the visible objects as meshes (each `geometry[i]` is object i's triangles in its own frame,
// placed and coloured by the description; a transform it carries is where its source put it, and
// the placement moves it from there). The volume and label voxels in `scene` stay. Needs a
// resolved description (tables and colours set, as io/scene_loader leaves it).
void compose_scene(const SceneDescription& description, const std::vector<TriangleMesh>& geometry, Scene& scene);
// Its two halves: the tables and background (cheap), and the visible objects as placed meshes.
void apply_tables(const SceneDescription& description, Scene& scene);
std::vector<TriangleMesh> place_objects(const SceneDescription& description,
                                        const std::vector<const TriangleMesh*>& geometry);

}  // namespace rvx
