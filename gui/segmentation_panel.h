#pragma once
// The segmentation dock: the label table (colour swatch, value, name, opacity, visible), from a
// label file or an atlas; each change re-renders.
#include <QWidget>

#include <functional>

#include "gui/scene_model.h"

class QTableWidget;
class QLabel;

namespace rvx::gui {

class SegmentationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SegmentationPanel(SceneModel* model, QWidget* parent = nullptr);
  QTableWidget* table() const { return table_; }

 Q_SIGNALS:
  void openLabelsRequested();

 private:
  enum Column { kColour, kValue, kName, kOpacity, kVisible };
  void refresh(unsigned parts);
  void cell_changed(int row, int column);
  void edit_label(int row, const std::function<void(LabelInfo&)>& change);
  void set_all_visible(bool visible);

  SceneModel* model_;
  QTableWidget* table_ = nullptr;
  QLabel* summary_ = nullptr;
  bool refreshing_ = false;
};

}  // namespace rvx::gui
