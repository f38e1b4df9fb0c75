#pragma once
// The objects dock: meshes and spheres in the scene (visible, colour, opacity; position in mm,
// rotation in degrees about x then y then z, scale; a sphere's radius), added and removed here.
#include <QWidget>

#include <array>
#include <functional>

#include "gui/scene_model.h"

class QCheckBox;
class QDoubleSpinBox;
class QListWidget;
class QPushButton;
class QSlider;

namespace rvx::gui {

class ObjectsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ObjectsPanel(SceneModel* model, QWidget* parent = nullptr);
  QListWidget* list() const { return list_; }
  // The numeric fields of the selected object, for tests: position x/y/z.
  QDoubleSpinBox* position_field(int axis) const { return translate_[std::size_t(axis)]; }

 Q_SIGNALS:
  void addMeshRequested();

 private:
  void refresh(unsigned parts);
  void show_selected();
  void edit_selected(const std::function<void(SceneObject&)>& change);
  void add_sphere();

  SceneModel* model_;
  QListWidget* list_ = nullptr;
  QWidget* details_ = nullptr;
  QPushButton* colour_ = nullptr;
  QDoubleSpinBox* opacity_ = nullptr;
  QDoubleSpinBox* radius_ = nullptr;
  std::array<QDoubleSpinBox*, 3> translate_{}, rotate_{};
  QDoubleSpinBox* scale_ = nullptr;
  QPushButton* remove_ = nullptr;
  bool refreshing_ = false;
};

}  // namespace rvx::gui
