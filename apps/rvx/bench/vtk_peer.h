#pragma once
// VTK 9's CPU ray caster (vtkFixedPointVolumeRayCastMapper) as a peer of our caster, run in a
// subprocess: Debian's python3-vtk9 with apps/rvx/bench/vtk_peer.py, under xvfb-run when there
// is no display (packaging/install-bench-peers.sh installs both; nothing in the build needs them).
//
// One VtkPeer is one long-lived VTK process, so that its frames can be interleaved with ours:
// load a volume once, set up a view (table, step, shading, viewport, threads), render warm
// frames, fetch the image. VTK's world is the volume's own frame (index * spacing, no origin or
// direction); vtk_view_of() maps our view into it, so both renderers see the same thing.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "render/image.h"
#include "scene/camera.h"
#include "scene/classification.h"
#include "scene/result.h"
#include "scene/volume.h"

namespace rvx {

// A camera in VTK's terms, in the volume's frame (mm along its index axes from voxel 0).
struct VtkCamera {
  glm::dvec3 position{0.0}, focal_point{0.0}, view_up{0.0, 0.0, 1.0};
  bool parallel = true;
  double parallel_scale_mm = 1.0;  // half the viewport height
  double view_angle_deg = 30.0;    // perspective: vertical field of view
  // The volume's axes form a left-handed frame in patient space: VTK's image is our image
  // mirrored left to right, and image() mirrors it back.
  bool mirrored = false;
};

// Our view of a scene holding `geometry`, as VTK's camera in the volume's frame. The direction
// must be orthonormal (it is for every scanner grid; a sheared grid has no VTK equivalent).
VtkCamera vtk_camera_of(const View& view, const VolumeGeometry& geometry);

struct VtkRenderSetup {
  TransferFunction table;   // colour and opacity per unit distance, as ours
  double step_mm = 0.5;
  bool shading = false;
  float ambient = 0.3f, diffuse = 0.7f, specular = 0.25f, specular_power = 24.f;
  int threads = 0;          // 0: VTK's default (all cores)
  int width = 512, height = 512;
  glm::vec3 background{0.f};
  VtkCamera camera;
};

struct VtkFrameTimes {
  std::vector<double> wall_ms;    // Render() of the window: ray casting and the image's display
  std::vector<double> mapper_ms;  // the mapper's own time for the frame
};

class VtkPeer {
 public:
  // Starts the peer, or says why it cannot run here (no VTK, no display and no xvfb-run, ...).
  // Environment: RVX_PYTHON (default /usr/bin/python3, Debian's, which python3-vtk9 serves),
  // RVX_VTK_PEER_SCRIPT (default: the script beside the sources or the installed one).
  static Result<VtkPeer> start();
  VtkPeer(VtkPeer&& other) noexcept;
  VtkPeer& operator=(VtkPeer&& other) noexcept;
  VtkPeer(const VtkPeer&) = delete;
  VtkPeer& operator=(const VtkPeer&) = delete;
  ~VtkPeer();

  const std::string& version() const { return version_; }

  // Hands the voxels over (a raw file in a temporary folder; VTK reads them once).
  Status load(const Volume& volume);
  Status setup(const VtkRenderSetup& setup);
  Result<VtkFrameTimes> render(int frames);
  // The last frame, top row first like ours, mirrored back when the camera was (see
  // VtkCamera::mirrored).
  Result<Image> image();

 private:
  VtkPeer() = default;
  // Sends one command line and waits (up to timeout_s) for its reply line.
  Result<std::string> call(const std::string& json_line, double timeout_s);
  Result<std::string> read_reply(double timeout_s);
  void stop();

  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1;
  std::string buffer_;  // bytes read past the last reply
  std::string temp_dir_;
  std::string version_;
  bool mirrored_ = false;
};

}  // namespace rvx
