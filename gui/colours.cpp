#include "gui/colours.h"

#include <QColorDialog>
#include <QPixmap>

namespace rvx::gui {

// Clamped: Qt refuses components outside 0..1 (tables may hold slightly brighter colours).
QColor to_qcolor(const glm::vec3& rgb) {
  const glm::vec3 c = glm::clamp(rgb, 0.f, 1.f);
  return QColor::fromRgbF(c.r, c.g, c.b);
}

QIcon swatch(const glm::vec3& rgb) {
  QPixmap pm(14, 14);
  pm.fill(to_qcolor(rgb));
  return QIcon(pm);
}

std::optional<glm::vec3> pick_colour(const glm::vec3& current, QWidget* parent, const QString& title) {
  const QColor chosen = QColorDialog::getColor(to_qcolor(current), parent, title);
  if (!chosen.isValid()) return std::nullopt;
  return glm::vec3(float(chosen.redF()), float(chosen.greenF()), float(chosen.blueF()));
}

}  // namespace rvx::gui
