#pragma once
// The 3D view: shows the controller's frames with the overlay, and turns mouse and keys into
// camera (and window/level) changes on the model.
//
//   left drag          orbit (turn about the scene centre)
//   middle drag        pan
//   right drag         window/level (horizontal: width, vertical: level), as radiology viewers;
//                      with Ctrl, or with "right drag zooms" chosen: zoom
//   wheel              zoom
//   arrows             orbit 5 degrees; Shift+arrows pan; + / - zoom; Home resets the view
#include <QImage>
#include <QTimer>
#include <QWidget>

#include <optional>

#include "gui/overlay.h"
#include "gui/render_controller.h"
#include "gui/scene_model.h"

namespace rvx::gui {

enum class StandardView { anterior, posterior, left, right, superior, inferior };
// The camera angles of a standard view (superior: anterior at the top; inferior: anterior at the
// top, patient's left on the right, as axial images are read).
void set_standard_view(Camera& camera, StandardView view);

class RenderView : public QWidget {
  Q_OBJECT
 public:
  RenderView(SceneModel* model, RenderController* controller, QWidget* parent = nullptr);

  void set_right_drag_window_level(bool on) { right_drag_window_level_ = on; }
  bool right_drag_window_level() const { return right_drag_window_level_; }
  void set_overlay_content(const OverlayContent& content);
  const OverlayContent& overlay_content() const { return overlay_; }
  void show_standard_view(StandardView view);
  void reset_view();

  const QImage& frame() const { return frame_; }
  const FrameInfo& frame_info() const { return info_; }
  QSize sizeHint() const override;
  void set_preferred_size(QSize size) { preferred_ = size; }

 Q_SIGNALS:
  // A frame was painted: `latency_ms` from the request's event to the end of the paint.
  void framePainted(const rvx::gui::FrameInfo& info, double latency_ms);
  // Window/level while right-dragging (for the status bar).
  void windowLevelChanged(double window, double level);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void on_model_changed(unsigned parts);
  void on_frame(const QImage& image, const FrameInfo& info);
  void change_camera(const Camera& camera, bool dragging);
  void pan_by(double dx_px, double dy_px);
  void zoom_by(double factor, bool dragging);

  SceneModel* model_;
  RenderController* controller_;
  QImage frame_;
  FrameInfo info_;
  bool painted_ = true;
  OverlayContent overlay_;
  bool right_drag_window_level_ = true;
  QSize preferred_{512, 512};

  // The drag in progress.
  Qt::MouseButton drag_button_ = Qt::NoButton;
  bool drag_zoom_ = false;
  QPointF drag_last_, drag_start_;
  Camera drag_camera_;
  std::optional<TransferFunction> drag_table_;  // the table window/level starts from
  bool dragging_ = false;  // changes come from a drag: reduced frames only until it pauses
  QTimer idle_;            // the drag paused: refine
};

}  // namespace rvx::gui
