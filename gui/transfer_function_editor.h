#pragma once
// The classification curve over the volume's histogram: the histogram in log counts, the
// opacity of each control point (vertical axis, square-root scaled so that the small opacities
// of soft tissue get room) joined piecewise linearly, each point filled with its colour, and the
// resulting colour ramp along the bottom.
//
//   click on empty space   add a point (colour interpolated)
//   drag a point           move it (value and opacity)
//   double-click a point   choose its colour
//   right-click a point    delete it (two points stay at least)
#include <QWidget>

#include <optional>

#include "scene/classification.h"
#include "scene/histogram.h"

namespace rvx::gui {

class TransferFunctionEditor : public QWidget {
  Q_OBJECT
 public:
  explicit TransferFunctionEditor(QWidget* parent = nullptr);

  void set_histogram(const Histogram& histogram);
  void set_table(const TransferFunction& table);
  const TransferFunction& table() const { return table_; }
  // The value axis shown: the histogram's range widened to hold every point.
  std::pair<double, double> value_range() const;

  // Positions in widget coordinates, for tests and for the mouse.
  QPointF point_position(std::size_t index) const;
  std::optional<std::size_t> point_at(const QPointF& pos) const;

  QSize sizeHint() const override { return {320, 170}; }
  QSize minimumSizeHint() const override { return {200, 120}; }

 Q_SIGNALS:
  void tableEdited(const rvx::TransferFunction& table);  // while dragging too

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;

 private:
  QRectF plot_rect() const;
  double x_of(double value) const;
  double value_of(double x) const;
  double y_of(double alpha) const;
  double alpha_of(double y) const;
  void edited();

  Histogram histogram_;
  TransferFunction table_;
  std::optional<std::size_t> dragging_;
  std::pair<double, double> range_{0.0, 1.0};  // fixed during a drag, so the axis stays put
};

}  // namespace rvx::gui
