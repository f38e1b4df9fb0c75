#pragma once
// One render as the command line and the application describe it: what to load, how to look at
// it, how to render it, and where the results go.
#include <string>

#include "render/caster.h"
#include "scene/camera.h"
#include "scene/scene_request.h"

namespace rvx {

struct RenderJob {
  SceneRequest scene;
  Camera camera;
  RenderSettings settings;
  std::string output_path;  // the image (.png, or .dcm: DICOM Secondary Capture); empty: none asked for
  std::string stats_path;   // the frame's counts and times as JSON; empty: none
  std::string scene_file;        // a scene file to load instead of the scene options
  std::string save_scene_path;   // write the scene the job describes to this scene file
  // The application only: save the rendered frame, or the whole window, and quit.
  std::string screenshot_path;
  std::string window_shot_path;
  // Frames rendered in one process (the first cold, the rest warm), the view turned by
  // turn_deg of azimuth from one to the next: what --stats' first_frame_ms and warm_* measure.
  int repeat = 1;
  double turn_deg = 0.0;
};

}  // namespace rvx
