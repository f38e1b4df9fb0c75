#include "gui/transfer_function_editor.h"

#include "gui/colours.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace rvx::gui {
namespace {

constexpr double kPickRadiusPx = 7.0;
constexpr double kRampHeightPx = 12.0;

QColor colour_of(const glm::vec4& rgba) { return to_qcolor(glm::vec3(rgba)); }

}  // namespace

TransferFunctionEditor::TransferFunctionEditor(QWidget* parent) : QWidget(parent) {
  setMouseTracking(false);
  setToolTip(tr("Click: add a point. Drag: move it. Double-click: its colour. Right-click: delete it."));
}

void TransferFunctionEditor::set_histogram(const Histogram& histogram) {
  histogram_ = histogram;
  range_ = value_range();
  update();
}

void TransferFunctionEditor::set_table(const TransferFunction& table) {
  table_ = table;
  if (!dragging_) range_ = value_range();
  update();
}

std::pair<double, double> TransferFunctionEditor::value_range() const {
  double lo = histogram_.counts.empty() ? 0.0 : histogram_.lo;
  double hi = histogram_.counts.empty() ? 1.0 : histogram_.hi;
  if (!table_.points.empty()) {
    if (histogram_.counts.empty()) {
      lo = table_.points.front().value;
      hi = table_.points.back().value;
    } else {
      lo = std::min(lo, table_.points.front().value);
      hi = std::max(hi, table_.points.back().value);
    }
  }
  if (!(hi > lo)) hi = lo + 1.0;
  return {lo, hi};
}

QRectF TransferFunctionEditor::plot_rect() const {
  return QRectF(6.0, 6.0, std::max(10.0, width() - 12.0), std::max(10.0, height() - 16.0 - kRampHeightPx));
}

double TransferFunctionEditor::x_of(double value) const {
  const QRectF r = plot_rect();
  return r.left() + (value - range_.first) / (range_.second - range_.first) * r.width();
}

double TransferFunctionEditor::value_of(double x) const {
  const QRectF r = plot_rect();
  return range_.first + (x - r.left()) / r.width() * (range_.second - range_.first);
}

double TransferFunctionEditor::y_of(double alpha) const {
  const QRectF r = plot_rect();
  return r.bottom() - std::sqrt(std::clamp(alpha, 0.0, 1.0)) * r.height();
}

double TransferFunctionEditor::alpha_of(double y) const {
  const QRectF r = plot_rect();
  const double s = std::clamp((r.bottom() - y) / r.height(), 0.0, 1.0);
  return s * s;
}

QPointF TransferFunctionEditor::point_position(std::size_t i) const {
  const ControlPoint& p = table_.points.at(i);
  return {x_of(p.value), y_of(p.rgba.a)};
}

std::optional<std::size_t> TransferFunctionEditor::point_at(const QPointF& pos) const {
  std::optional<std::size_t> best;
  double best_d = kPickRadiusPx;
  for (std::size_t i = 0; i < table_.points.size(); ++i) {
    const QPointF d = point_position(i) - pos;
    const double dist = std::hypot(d.x(), d.y());
    if (dist <= best_d) {
      best_d = dist;
      best = i;
    }
  }
  return best;
}

void TransferFunctionEditor::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  const QRectF r = plot_rect();
  p.fillRect(r, QColor(30, 30, 34));

  // Histogram, log counts.
  if (!histogram_.counts.empty()) {
    double top = 0.0;
    for (auto c : histogram_.counts) top = std::max(top, std::log1p(double(c)));
    if (top > 0.0) {
      QPainterPath area;
      area.moveTo(x_of(histogram_.lo), r.bottom());
      for (std::size_t i = 0; i < histogram_.counts.size(); ++i) {
        const double h = std::log1p(double(histogram_.counts[i])) / top * r.height();
        area.lineTo(x_of(histogram_.bin_start(i)), r.bottom() - h);
        area.lineTo(x_of(histogram_.bin_start(i + 1)), r.bottom() - h);
      }
      area.lineTo(x_of(histogram_.hi), r.bottom());
      area.closeSubpath();
      p.fillPath(area, QColor(110, 110, 120));
    }
  }
  // Opacity grid at 0.01, 0.1, 0.5.
  p.setPen(QPen(QColor(70, 70, 80), 1, Qt::DotLine));
  for (double a : {0.01, 0.1, 0.5}) p.drawLine(QPointF(r.left(), y_of(a)), QPointF(r.right(), y_of(a)));

  p.setRenderHint(QPainter::Antialiasing, true);
  if (!table_.points.empty()) {
    QPainterPath curve;
    curve.moveTo(r.left(), y_of(table_.points.front().rgba.a));
    for (std::size_t i = 0; i < table_.points.size(); ++i) curve.lineTo(point_position(i));
    curve.lineTo(r.right(), y_of(table_.points.back().rgba.a));
    p.setPen(QPen(QColor(255, 220, 120), 2));
    p.setBrush(Qt::NoBrush);
    p.drawPath(curve);
    for (std::size_t i = 0; i < table_.points.size(); ++i) {
      p.setPen(QPen(dragging_ == i ? QColor(255, 255, 255) : QColor(20, 20, 20), 1.5));
      p.setBrush(colour_of(table_.points[i].rgba));
      p.drawEllipse(point_position(i), 5.0, 5.0);
    }
  }
  // The colour ramp the table gives along the value axis.
  const QRectF ramp(r.left(), r.bottom() + 4.0, r.width(), kRampHeightPx);
  for (int x = 0; x < int(ramp.width()); ++x) {
    const double v = value_of(ramp.left() + x + 0.5);
    p.setPen(colour_of(table_.evaluate(v)));
    p.drawLine(QPointF(ramp.left() + x + 0.5, ramp.top()), QPointF(ramp.left() + x + 0.5, ramp.bottom()));
  }
}

void TransferFunctionEditor::edited() {
  update();
  Q_EMIT tableEdited(table_);
}

void TransferFunctionEditor::mousePressEvent(QMouseEvent* event) {
  const QPointF pos = event->position();
  const auto hit = point_at(pos);
  if (event->button() == Qt::RightButton) {
    if (hit && table_.points.size() > 2) {
      table_.points.erase(table_.points.begin() + std::ptrdiff_t(*hit));
      edited();
    }
    return;
  }
  if (event->button() != Qt::LeftButton) return;
  range_ = value_range();
  if (hit) {
    dragging_ = hit;
    update();
    return;
  }
  if (!plot_rect().contains(pos)) return;
  ControlPoint cp;
  cp.value = value_of(pos.x());
  cp.rgba = table_.evaluate(cp.value);
  cp.rgba.a = float(alpha_of(pos.y()));
  const auto at = std::upper_bound(table_.points.begin(), table_.points.end(), cp.value,
                                   [](double v, const ControlPoint& p) { return v < p.value; });
  dragging_ = std::size_t(at - table_.points.begin());
  table_.points.insert(at, cp);
  edited();
}

void TransferFunctionEditor::mouseMoveEvent(QMouseEvent* event) {
  if (!dragging_) return;
  const std::size_t i = *dragging_;
  const QPointF pos = event->position();
  // Between its neighbours: the table stays sorted.
  double v = value_of(pos.x());
  if (i > 0) v = std::max(v, table_.points[i - 1].value);
  if (i + 1 < table_.points.size()) v = std::min(v, table_.points[i + 1].value);
  table_.points[i].value = v;
  table_.points[i].rgba.a = float(alpha_of(pos.y()));
  edited();
}

void TransferFunctionEditor::mouseReleaseEvent(QMouseEvent*) {
  dragging_.reset();
  range_ = value_range();
  update();
}

void TransferFunctionEditor::mouseDoubleClickEvent(QMouseEvent* event) {
  const auto hit = point_at(event->position());
  if (!hit) return;
  dragging_.reset();
  ControlPoint& cp = table_.points[*hit];
  const auto chosen = pick_colour(glm::vec3(cp.rgba), this, tr("Colour of the point"));
  if (!chosen) return;
  cp.rgba = glm::vec4(*chosen, cp.rgba.a);
  edited();
}

}  // namespace rvx::gui
