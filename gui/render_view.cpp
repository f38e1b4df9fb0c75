#include "gui/render_view.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace rvx::gui {
namespace {

constexpr double kOrbitDegPerPx = 0.4;
constexpr int kIdleRefineMs = 120;

}  // namespace

void set_standard_view(Camera& camera, StandardView view) {
  camera.pan_mm = glm::dvec2(0.0);
  switch (view) {
    case StandardView::anterior: camera.azimuth_deg = 0.0; camera.elevation_deg = 0.0; break;
    case StandardView::posterior: camera.azimuth_deg = 180.0; camera.elevation_deg = 0.0; break;
    case StandardView::left: camera.azimuth_deg = -90.0; camera.elevation_deg = 0.0; break;
    case StandardView::right: camera.azimuth_deg = 90.0; camera.elevation_deg = 0.0; break;
    case StandardView::superior: camera.azimuth_deg = 180.0; camera.elevation_deg = 90.0; break;
    case StandardView::inferior: camera.azimuth_deg = 0.0; camera.elevation_deg = -90.0; break;
  }
}

RenderView::RenderView(SceneModel* model, RenderController* controller, QWidget* parent)
    : QWidget(parent), model_(model), controller_(controller) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(64, 64);
  idle_.setSingleShot(true);
  idle_.setInterval(kIdleRefineMs);
  connect(&idle_, &QTimer::timeout, this, [this] { controller_->request_view(RenderController::Mode::full_only); });
  connect(model_, &SceneModel::changed, this, &RenderView::on_model_changed);
  connect(controller_, &RenderController::frameReady, this, &RenderView::on_frame);
}

QSize RenderView::sizeHint() const { return preferred_; }

void RenderView::set_overlay_content(const OverlayContent& content) {
  overlay_ = content;
  update();
}

void RenderView::on_model_changed(unsigned) {
  if (dragging_) {
    controller_->request_view(RenderController::Mode::preview_only);
    idle_.start();
  } else {
    controller_->request_view(RenderController::Mode::preview_then_full);
  }
}

void RenderView::on_frame(const QImage& image, const FrameInfo& info) {
  // A frame finished just before a newer request cancelled it: older than what is shown.
  if (!frame_.isNull() && info.request < info_.request) return;
  frame_ = image;
  info_ = info;
  painted_ = false;
  update();
}

void RenderView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  const glm::vec3 bg = model_->description().background;
  p.fillRect(rect(), QColor::fromRgbF(bg.r, bg.g, bg.b));
  if (!frame_.isNull()) {
    // Frames are rendered at the viewport size in device pixels; shown 1:1 (scaled only while a
    // resize is on its way).
    p.setRenderHint(QPainter::SmoothPixmapTransform, true);
    p.drawImage(QRectF(rect()), frame_);
  }
  // The overlay describes the frame shown (during a drag the model's camera is a step ahead).
  const Camera& shown = frame_.isNull() ? model_->description().camera : info_.camera;
  const double px_mm = info_.pixel_size_mm * double(shown.width) / std::max(1, width());
  paint_overlay(p, rect(), shown, frame_.isNull() ? 0.0 : px_mm, overlay_);
  p.end();
  if (!painted_ && !frame_.isNull()) {
    painted_ = true;
    const double ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - info_.requested).count();
    Q_EMIT framePainted(info_, ms);
  }
}

void RenderView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  const double dpr = devicePixelRatioF();
  model_->set_viewport(std::max(16, int(std::lround(width() * dpr))), std::max(16, int(std::lround(height() * dpr))));
}

void RenderView::change_camera(const Camera& camera, bool dragging) {
  dragging_ = dragging;
  model_->set_camera(camera);
}

void RenderView::pan_by(double dx_px, double dy_px) {
  Camera c = model_->description().camera;
  const double dpr = devicePixelRatioF();
  const double mm = info_.pixel_size_mm > 0.0 ? info_.pixel_size_mm : 1.0;
  c.pan_mm += glm::dvec2(dx_px * dpr * mm, -dy_px * dpr * mm);
  change_camera(c, dragging_);
}

void RenderView::zoom_by(double factor, bool dragging) {
  Camera c = model_->description().camera;
  c.zoom = std::clamp(c.zoom * factor, 0.05, 200.0);
  change_camera(c, dragging);
}

void RenderView::show_standard_view(StandardView view) {
  Camera c = model_->description().camera;
  set_standard_view(c, view);
  change_camera(c, false);
}

void RenderView::reset_view() {
  Camera c = model_->description().camera;
  set_standard_view(c, StandardView::anterior);
  c.zoom = 1.0;
  change_camera(c, false);
}

void RenderView::mousePressEvent(QMouseEvent* event) {
  if (drag_button_ != Qt::NoButton) return;
  drag_button_ = event->button();
  drag_start_ = drag_last_ = event->position();
  drag_camera_ = model_->description().camera;
  drag_zoom_ = drag_button_ == Qt::RightButton &&
               (!right_drag_window_level_ || (event->modifiers() & Qt::ControlModifier) ||
                !model_->volume_info().present || !model_->description().classification.table);
  drag_table_.reset();
  if (drag_button_ == Qt::RightButton && !drag_zoom_) drag_table_ = model_->description().classification.table;
  setFocus();
}

void RenderView::mouseMoveEvent(QMouseEvent* event) {
  if (drag_button_ == Qt::NoButton) return;
  const QPointF pos = event->position();
  const QPointF d = pos - drag_last_;
  drag_last_ = pos;
  dragging_ = true;
  if (drag_button_ == Qt::LeftButton) {
    Camera c = model_->description().camera;
    c.azimuth_deg = std::remainder(c.azimuth_deg + kOrbitDegPerPx * d.x(), 360.0);
    c.elevation_deg = std::clamp(c.elevation_deg + kOrbitDegPerPx * d.y(), -90.0, 90.0);
    change_camera(c, true);
  } else if (drag_button_ == Qt::MiddleButton) {
    pan_by(d.x(), d.y());
  } else if (drag_button_ == Qt::RightButton && drag_zoom_) {
    zoom_by(std::exp(-0.01 * d.y()), true);
  } else if (drag_button_ == Qt::RightButton && drag_table_ && !drag_table_->points.empty()) {
    // Window/level over the table as it was at the press: right widens, down raises the level.
    const QPointF total = pos - drag_start_;
    const double first = drag_table_->points.front().value, last = drag_table_->points.back().value;
    const VolumeInfo& vi = model_->volume_info();
    const double range = std::max(vi.hi - vi.lo, 1e-6);
    const double w0 = std::max(last - first, range * 1e-3);
    const double window = w0 * std::exp(total.x() / 200.0);
    const double level = 0.5 * (first + last) + total.y() * range / 800.0;
    model_->set_classification_table(apply_window_level(*drag_table_, window, level));
    Q_EMIT windowLevelChanged(window, level);
  }
}

void RenderView::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != drag_button_) return;
  drag_button_ = Qt::NoButton;
  drag_table_.reset();
  idle_.stop();
  if (dragging_) {
    dragging_ = false;
    controller_->request_view(RenderController::Mode::full_only);
  }
}

void RenderView::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps != 0.0) zoom_by(std::pow(1.15, steps), false);
  event->accept();
}

void RenderView::keyPressEvent(QKeyEvent* event) {
  Camera c = model_->description().camera;
  const bool shift = event->modifiers() & Qt::ShiftModifier;
  const double step = 5.0;
  switch (event->key()) {
    case Qt::Key_Left:
      if (shift) return pan_by(-20.0, 0.0);
      c.azimuth_deg = std::remainder(c.azimuth_deg - step, 360.0);
      break;
    case Qt::Key_Right:
      if (shift) return pan_by(20.0, 0.0);
      c.azimuth_deg = std::remainder(c.azimuth_deg + step, 360.0);
      break;
    case Qt::Key_Up:  // as a drag upward
      if (shift) return pan_by(0.0, -20.0);
      c.elevation_deg -= step;
      break;
    case Qt::Key_Down:
      if (shift) return pan_by(0.0, 20.0);
      c.elevation_deg += step;
      break;
    case Qt::Key_Plus:
    case Qt::Key_Equal:
    case Qt::Key_PageUp: return zoom_by(1.15, false);
    case Qt::Key_Minus:
    case Qt::Key_PageDown: return zoom_by(1.0 / 1.15, false);
    case Qt::Key_Home: return reset_view();
    default: QWidget::keyPressEvent(event); return;
  }
  c.elevation_deg = std::clamp(c.elevation_deg, -90.0, 90.0);
  change_camera(c, false);
}

}  // namespace rvx::gui
