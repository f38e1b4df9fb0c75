#pragma once
// The application window: shows the scene rendered by the shared caster. The frame renders on a
// worker thread, tile by tile from the centre out, and a newer request cancels the one in flight.
#include <QLabel>
#include <QMainWindow>

#include <atomic>
#include <memory>
#include <thread>

#include "cli/options.h"
#include "render/caster.h"
#include "render/frame_cache.h"
#include "render/image.h"
#include "render/surface/prepared_faces.h"
#include "scene/scene.h"

namespace rvx::gui {

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // With a non-empty `grab_path`, the window saves itself there after its first finished frame
  // and closes: the same image a user sees, for reports and for tests.
  MainWindow(Scene scene, RenderJob job, std::string grab_path = {});
  ~MainWindow() override;

 protected:
  void resizeEvent(QResizeEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void start_render();
  void stop_render();
  void show_image(const Image& image);

  Scene scene_;
  RenderJob job_;
  QLabel* view_ = nullptr;
  std::thread worker_;
  std::atomic<bool> cancel_{false};
  std::string grab_path_;
  // Empty-space bricks, surface buffers and prepared faces kept across frames: turning the view
  // rebuilds no bricks and allocates nothing new. Only one frame renders at a time (start_render
  // joins the previous worker first).
  FrameCache frame_cache_;
  PreparedFaces prepared_faces_;
};

// Parses the same options as `rvx render`, opens the window, runs the event loop. With -o the
// window is saved to that PNG after its first frame and the application quits.
int run_application(int argc, char** argv);

}  // namespace rvx::gui
