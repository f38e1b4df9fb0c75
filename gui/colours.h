#pragma once
// The scene's colours (linear 0..1 RGB as glm vectors) in Qt's widgets: swatches and the colour
// dialog, one conversion for every panel.
#include <QColor>
#include <QIcon>
#include <QString>

#include <glm/glm.hpp>
#include <optional>

class QWidget;

namespace rvx::gui {

QColor to_qcolor(const glm::vec3& rgb);
// A small square of the colour, for list and table rows.
QIcon swatch(const glm::vec3& rgb);
// The colour the user picks in Qt's dialog, starting from `current`; nullopt when cancelled.
std::optional<glm::vec3> pick_colour(const glm::vec3& current, QWidget* parent, const QString& title);

}  // namespace rvx::gui
