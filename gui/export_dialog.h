#pragma once
// File > Export Image: format (PNG or DICOM Secondary Capture), size, annotation, an anonymised
// label; then the offscreen render with a progress bar and Cancel.
#include <QDialog>

#include "gui/image_export.h"

class QCheckBox;
class QComboBox;
class QLineEdit;
class QSpinBox;

namespace rvx::gui {

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  ExportDialog(SceneModel* model, RenderController* controller, QWidget* parent = nullptr);

 private:
  void choose_path();
  void run();

  SceneModel* model_;
  RenderController* controller_;
  QComboBox* format_ = nullptr;
  QSpinBox* longest_ = nullptr;
  QCheckBox* annotate_ = nullptr;
  QCheckBox* anonymise_ = nullptr;
  QLineEdit* label_ = nullptr;
  QLineEdit* path_ = nullptr;
};

}  // namespace rvx::gui
