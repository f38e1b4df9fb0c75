#pragma once
// The classification dock: the curve over the histogram, presets, window/level, the opacity unit
// distance, shading, and loading or saving a table.
#include <QWidget>

#include "gui/scene_model.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;

namespace rvx::gui {

class TransferFunctionEditor;

class ClassificationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ClassificationPanel(SceneModel* model, QWidget* parent = nullptr);
  TransferFunctionEditor* editor() const { return editor_; }
  QComboBox* presets() const { return presets_; }

 private:
  void refresh(unsigned parts);
  void choose_preset(int index);
  void set_window_level();
  void load_table();
  void save_table();

  SceneModel* model_;
  TransferFunctionEditor* editor_ = nullptr;
  QComboBox* presets_ = nullptr;
  QDoubleSpinBox* window_ = nullptr;
  QDoubleSpinBox* level_ = nullptr;
  QDoubleSpinBox* unit_distance_ = nullptr;
  QCheckBox* shading_ = nullptr;
  QLabel* name_ = nullptr;
  bool refreshing_ = false;
};

}  // namespace rvx::gui
