#pragma once
// What to load for a scene: plain data filled by the command line or the application and turned
// into a Scene by io/scene_loader.
#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scene/beam.h"

namespace rvx {

struct MeshRequest {
  std::string path;
  std::optional<glm::vec3> color;  // 0..1
  std::optional<float> opacity;    // 0..1
  // Placement into patient space: "t=x,y,z;r=rx,ry,rz;s=k" or a 4x4 matrix file; empty: the
  // file is in patient mm already. Parsed by io/mesh_io (parse_mesh_transform).
  std::string transform;
};

// How beams are drawn, where given (unset fields keep the beam's own or the default).
struct BeamStyle {
  std::optional<glm::vec3> color;
  std::optional<bool> surface;
  std::optional<float> surface_opacity;
  std::optional<bool> highlight;
  std::optional<float> tint_strength;
  bool operator==(const BeamStyle&) const = default;
};

// A beam given by its numbers rather than a plan, and its own style over the scene's.
struct ManualBeam {
  Beam beam;
  BeamStyle style;
  bool operator==(const ManualBeam&) const = default;
};

// A spherical target (the seed paper's tumour), drawn as a mesh.
struct TargetSphere {
  glm::dvec3 center_mm{0.0};
  double radius_mm = 10.0;
  std::optional<glm::vec3> color;  // default red
  std::optional<float> opacity;    // default 0.6
  bool operator==(const TargetSphere&) const = default;
};

// The radiotherapy part of a scene (see scene/beam.h, io/rt_plan.h, io/rt_struct.h; io/rt_scene
// loads it): the same in a request and in a scene description.
struct RadiotherapyChoice {
  std::string rtplan_path;        // RT Plan whose beams are shown
  std::string beam_filter;        // beams of the plan to show (names or numbers); empty: all
  bool arc = false;               // dynamic beams swept through all control points
  std::vector<ManualBeam> beams;  // beams given by their numbers
  // Styles for the beams named first ("" or a name: every beam or that one, in this order; a
  // manual beam's own style wins).
  std::vector<std::pair<std::string, BeamStyle>> beam_styles;
  std::vector<TargetSphere> spheres;
  std::string rtstruct_path;      // RT Structure Set drawn on the volume's grid
  std::string roi_filter;         // ROIs to draw (names or numbers); empty: all but EXTERNAL
  bool rtstruct_surfaces = false; // ROIs as smooth surfaces instead of labels

  bool empty() const { return *this == RadiotherapyChoice{}; }
  bool operator==(const RadiotherapyChoice&) const = default;
};

struct SceneRequest {
  std::string volume_path;        // empty: no volume (unless demo); file or DICOM folder
  std::string series_uid;         // DICOM series (or "UID#n" stack) to load; empty: the only one
  bool strict_spacing = false;    // refuse variable DICOM slice spacing instead of resampling it
  std::vector<MeshRequest> meshes;
  std::string transfer_function_path;  // a preset name (ct-bone, ...) or a JSON file; empty: default
  std::optional<double> window, level;  // remap the table, or a greyscale ramp (see classification.h)
  std::string labels_path;              // label volume (NIfTI), resampled onto the volume's grid
  std::string label_table_path;         // JSON, or mricron .txt (+ .lut) / .lut; empty: see loader
  std::optional<glm::vec3> background;  // 0..1; default black
  RadiotherapyChoice radiotherapy;
  bool demo = false;              // the embedded demo scene; files given are added to it
};

}  // namespace rvx
