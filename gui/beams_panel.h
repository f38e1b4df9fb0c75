#pragma once
// The beams dock: the radiotherapy beams of the scene (from an RT Plan or given by their numbers),
// one row each: name, gantry and couch angles, surface shown, anatomy highlighted, colour, surface
// opacity. Each change re-renders and is kept in the scene (a saved scene restores it).
#include <QWidget>

#include <functional>

#include "gui/scene_model.h"

class QLabel;
class QTableWidget;

namespace rvx::gui {

class BeamsPanel : public QWidget {
  Q_OBJECT
 public:
  enum Column { kColour, kName, kGantry, kCouch, kSurface, kHighlight, kOpacity };
  explicit BeamsPanel(SceneModel* model, QWidget* parent = nullptr);
  QTableWidget* table() const { return table_; }

 Q_SIGNALS:
  void openPlanRequested();

 private:
  void refresh(unsigned parts);
  void cell_changed(int row, int column);
  void edit_beam(int row, const std::function<void(BeamStyle&)>& change);

  SceneModel* model_;
  QTableWidget* table_ = nullptr;
  QLabel* summary_ = nullptr;
  bool refreshing_ = false;
};

}  // namespace rvx::gui
