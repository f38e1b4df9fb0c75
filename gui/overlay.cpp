#include "gui/overlay.h"

#include <QFontMetrics>
#include <QPainterPath>
#include <QPolygonF>
#include <QStringList>

#include <algorithm>
#include <array>
#include <cmath>

#include "gui/scene_model.h"
#include "scene/orientation.h"

namespace rvx::gui {
namespace {

// Light text with a dark outline: legible over bone and over black.
void outlined_text(QPainter& p, const QPointF& at, const QString& text, const QFont& font) {
  QPainterPath path;
  path.addText(at, font, text);
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setPen(QPen(QColor(0, 0, 0, 200), std::max(2.0, font.pixelSize() / 6.0), Qt::SolidLine, Qt::RoundCap,
                Qt::RoundJoin));
  p.setBrush(Qt::NoBrush);
  p.drawPath(path);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(255, 255, 235));
  p.drawPath(path);
  p.restore();
}

// Text with its box aligned to `anchor` by `align` (Qt::AlignLeft/Right/HCenter | Top/Bottom/VCenter).
void aligned_text(QPainter& p, const QPointF& anchor, int align, const QString& text, const QFont& font) {
  const QFontMetricsF fm(font);
  const double w = fm.horizontalAdvance(text), ascent = fm.ascent(), h = fm.ascent() + fm.descent();
  double x = anchor.x(), y = anchor.y();
  if (align & Qt::AlignRight) x -= w;
  else if (align & Qt::AlignHCenter) x -= 0.5 * w;
  if (align & Qt::AlignBottom) y -= h;
  else if (align & Qt::AlignVCenter) y -= 0.5 * h;
  outlined_text(p, QPointF(x, y + ascent), text, font);
}

void paint_cube(QPainter& p, const QPointF& centre, double size, const Camera& camera) {
  const View v = make_view(camera, glm::dvec3(0.0), 1.0);
  auto screen = [&](const glm::dvec3& w) {
    return QPointF(centre.x() + 0.5 * size * glm::dot(w, v.right), centre.y() - 0.5 * size * glm::dot(w, v.up));
  };
  struct Face {
    glm::dvec3 normal;
    QChar letter;
    QColor colour;
  };
  // Patient axes coloured as viewers do: left-right red, anterior-posterior green, superior-inferior blue.
  const std::array<Face, 6> faces{{{{1, 0, 0}, 'L', QColor(200, 70, 70)},
                                   {{-1, 0, 0}, 'R', QColor(200, 70, 70)},
                                   {{0, 1, 0}, 'P', QColor(70, 170, 70)},
                                   {{0, -1, 0}, 'A', QColor(70, 170, 70)},
                                   {{0, 0, 1}, 'S', QColor(80, 110, 210)},
                                   {{0, 0, -1}, 'I', QColor(80, 110, 210)}}};
  QFont font = p.font();
  font.setPixelSize(std::max(8, int(size * 0.3)));
  font.setBold(true);
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  for (const Face& f : faces) {
    const double facing = -glm::dot(f.normal, v.forward);
    if (facing <= 1e-6) continue;  // faces away: hidden behind the visible ones
    // The face's corners: normal/2 plus the two other axes' combinations.
    const int a = f.normal.x != 0 ? 0 : (f.normal.y != 0 ? 1 : 2);
    glm::dvec3 u(0.0), w(0.0);
    u[(a + 1) % 3] = 0.5;
    w[(a + 2) % 3] = 0.5;
    const glm::dvec3 c = 0.5 * f.normal;
    QPolygonF poly;
    poly << screen(c - u - w) << screen(c + u - w) << screen(c + u + w) << screen(c - u + w);
    QColor fill = f.colour;
    fill = fill.darker(int(100 + 60 * (1.0 - facing)));
    fill.setAlpha(200);
    p.setPen(QPen(QColor(20, 20, 20, 220), 1.0));
    p.setBrush(fill);
    p.drawPolygon(poly);
    if (facing > 0.3) {
      const QPointF mid = screen(c);
      const QFontMetricsF fm(font);
      const QString letter(f.letter);
      p.setPen(QColor(255, 255, 255));
      p.drawText(QPointF(mid.x() - 0.5 * fm.horizontalAdvance(letter), mid.y() + 0.35 * fm.ascent()), letter);
    }
  }
  p.restore();
}

// 1, 2 or 5 times a power of ten, at most `max_mm`.
double nice_length(double max_mm) {
  const double decade = std::pow(10.0, std::floor(std::log10(max_mm)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= max_mm) return m * decade;
  return decade;
}

}  // namespace

void paint_overlay(QPainter& p, const QRect& rect, const Camera& camera, double pixel_size_mm,
                   const OverlayContent& content) {
  const int side = std::min(rect.width(), rect.height());
  QFont font = p.font();
  font.setPixelSize(std::clamp(side / 36, 10, 64));
  const double margin = std::max(4.0, font.pixelSize() * 0.5);
  const QRectF r(rect);

  if (content.orientation_labels) {
    const ViewOrientation o = view_orientation(camera);
    QFont big = font;
    big.setPixelSize(int(font.pixelSize() * 1.3));
    big.setBold(true);
    aligned_text(p, QPointF(r.center().x(), r.top() + margin), Qt::AlignHCenter | Qt::AlignTop,
                 QString::fromStdString(o.top), big);
    aligned_text(p, QPointF(r.center().x(), r.bottom() - margin), Qt::AlignHCenter | Qt::AlignBottom,
                 QString::fromStdString(o.bottom), big);
    aligned_text(p, QPointF(r.left() + margin, r.center().y()), Qt::AlignLeft | Qt::AlignVCenter,
                 QString::fromStdString(o.left), big);
    aligned_text(p, QPointF(r.right() - margin, r.center().y()), Qt::AlignRight | Qt::AlignVCenter,
                 QString::fromStdString(o.right), big);
  }
  const double line = QFontMetricsF(font).height();
  // Top left: patient and study; top right: the classification.
  double y = r.top() + margin;
  for (const QString& t : {content.patient, content.study}) {
    if (t.isEmpty()) continue;
    aligned_text(p, QPointF(r.left() + margin, y), Qt::AlignLeft | Qt::AlignTop, t, font);
    y += line;
  }
  if (!content.classification.isEmpty())
    aligned_text(p, QPointF(r.right() - margin, r.top() + margin), Qt::AlignRight | Qt::AlignTop,
                 content.classification, font);
  if (!content.status.isEmpty())
    aligned_text(p, QPointF(r.right() - margin, r.top() + margin + line), Qt::AlignRight | Qt::AlignTop,
                 content.status, font);

  // Bottom left: the orientation cube; bottom right: scale bar over the brand.
  if (content.orientation_cube) {
    const double size = std::clamp(side * 0.11, 28.0, 160.0);
    paint_cube(p, QPointF(r.left() + margin + 0.75 * size, r.bottom() - margin - 0.75 * size), size, camera);
  }
  double bottom = r.bottom() - margin;
  if (!content.brand.isEmpty()) {
    aligned_text(p, QPointF(r.right() - margin, bottom), Qt::AlignRight | Qt::AlignBottom, content.brand, font);
    bottom -= line;
  }
  if (content.scale_bar && camera.projection == Projection::parallel && pixel_size_mm > 0.0) {
    const double length_mm = nice_length(0.25 * r.width() * pixel_size_mm);
    const double px = length_mm / pixel_size_mm;
    const double x1 = r.right() - margin, x0 = x1 - px, yb = bottom - 0.3 * line;
    const double tick = 0.35 * line;
    p.save();
    p.setRenderHint(QPainter::Antialiasing, true);
    for (const auto& [pen_width, colour] : {std::pair{5.0, QColor(0, 0, 0, 200)}, std::pair{2.0, QColor(255, 255, 235)}}) {
      p.setPen(QPen(colour, pen_width, Qt::SolidLine, Qt::FlatCap));
      p.drawLine(QPointF(x0, yb), QPointF(x1, yb));
      p.drawLine(QPointF(x0, yb - tick), QPointF(x0, yb));
      p.drawLine(QPointF(x1, yb - tick), QPointF(x1, yb));
    }
    p.restore();
    aligned_text(p, QPointF(0.5 * (x0 + x1), yb - tick), Qt::AlignHCenter | Qt::AlignBottom,
                 QString("%1 mm").arg(length_mm), font);
  }
}

OverlayContent scene_annotation(const SceneModel& model, const QString& anonymised) {
  OverlayContent c;
  const auto& ps = model.volume_info().patient_study;
  if (!anonymised.isEmpty()) {
    c.patient = anonymised;
  } else if (ps) {
    c.patient = display_person_name(ps->patient_name);
    if (!ps->patient_id.empty()) c.patient += "  ID " + QString::fromStdString(ps->patient_id);
  }
  if (ps && anonymised.isEmpty()) {
    QStringList study;
    if (!ps->study_date.empty()) study << display_date(ps->study_date);
    if (!ps->study_description.empty()) study << QString::fromStdString(ps->study_description);
    if (!ps->series_description.empty()) study << QString::fromStdString(ps->series_description);
    c.study = study.join("  ");
  }
  if (model.volume_info().present)
    c.classification = QString::fromStdString(model.description().classification.display_name());
  return c;
}

QString display_person_name(const std::string& dicom_name) {
  const QStringList parts = QString::fromStdString(dicom_name).split('^');
  if (parts.isEmpty() || parts[0].isEmpty()) return QString::fromStdString(dicom_name).trimmed();
  QString out = parts[0].toUpper();
  QStringList given;
  for (int i = 1; i < parts.size() && i < 3; ++i)
    if (!parts[i].isEmpty()) given << parts[i];
  if (!given.isEmpty()) out += ", " + given.join(' ');
  return out;
}

QString display_date(const std::string& d) {
  if (d.size() == 8 && std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return QString::fromStdString(d.substr(0, 4) + "-" + d.substr(4, 2) + "-" + d.substr(6, 2));
  return QString::fromStdString(d);
}

}  // namespace rvx::gui
