#pragma once
// The render settings dock: surface method (brute, rects, grid) and its cells, the intersection
// test, projection and field of view, sample step, early ray termination, empty-space skipping,
// opacity correction, sampling jitter, image-space refinement and its tolerance, background.
#include <QWidget>

#include "gui/scene_model.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QPushButton;
class QSpinBox;

namespace rvx::gui {

class RenderSettingsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit RenderSettingsPanel(SceneModel* model, QWidget* parent = nullptr);
  QComboBox* method() const { return method_; }
  QComboBox* classify() const { return classify_; }
  QCheckBox* jitter() const { return jitter_; }
  QComboBox* refine() const { return refine_; }
  QDoubleSpinBox* refine_tolerance() const { return refine_tolerance_; }

 private:
  void refresh(unsigned parts);
  void store();

  SceneModel* model_;
  QComboBox* method_ = nullptr;
  QSpinBox* cells_ = nullptr;
  QComboBox* intersect_ = nullptr;
  QComboBox* classify_ = nullptr;
  QComboBox* projection_ = nullptr;
  QDoubleSpinBox* fov_ = nullptr;
  QDoubleSpinBox* step_ = nullptr;
  QDoubleSpinBox* ert_ = nullptr;
  QCheckBox* ess_ = nullptr;
  QCheckBox* opacity_correction_ = nullptr;
  QCheckBox* jitter_ = nullptr;
  QComboBox* refine_ = nullptr;
  QDoubleSpinBox* refine_tolerance_ = nullptr;
  QPushButton* background_ = nullptr;
  bool refreshing_ = false;
};

}  // namespace rvx::gui
