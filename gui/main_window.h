#pragma once
// The application window: menus, the 3D view in the middle, the panels in docks, the status
// bar; opening files (menus, drag and drop, recent files) and saving scenes. Loads run in the
// background; a failed one names the file and the problem in a dialog and leaves the scene as it
// was.
#include <QMainWindow>
#include <QPointer>

#include <functional>
#include <string>

#include "gui/recent_files.h"
#include "gui/render_controller.h"
#include "gui/render_view.h"
#include "gui/scene_model.h"
#include "io/dicom_series.h"

class QLabel;
class QMessageBox;

namespace rvx::gui {

class BeamsPanel;
class ClassificationPanel;
class DicomBrowser;
class ObjectsPanel;
class RenderSettingsPanel;
class SegmentationPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  MainWindow();
  ~MainWindow() override;

  SceneModel* model() const { return model_; }
  RenderController* controller() const { return controller_; }
  RenderView* view() const { return view_; }
  ClassificationPanel* classification_panel() const { return classification_; }
  SegmentationPanel* segmentation_panel() const { return segmentation_; }
  ObjectsPanel* objects_panel() const { return objects_; }
  RenderSettingsPanel* render_settings_panel() const { return render_settings_; }
  BeamsPanel* beams_panel() const { return beams_; }
  // The last error shown (tests read it; the dialog itself does not block).
  const QString& last_error() const { return last_error_; }
  // Whether a load is running.
  bool loading() const { return loads_ > 0; }

  // Opens whatever `path` is: a DICOM folder or file (the series browser), a volume, a scene
  // file, a mesh (added). `as_labels`: a volume file as the label volume instead.
  void open_path(const QString& path, bool as_labels = false);
  void open_volume_file(const QString& path);
  void open_dicom_folder(const QString& folder);
  void load_dicom_stack(const DicomStack& stack, const QString& folder);
  void open_labels(const QString& path);
  void add_meshes(const QStringList& paths);
  void open_scene_file(const QString& path);
  // Adds an RT Plan's beams or an RT Structure Set's ROIs to the scene (reloaded with them; the
  // plan or structure set must belong to the volume's frame of reference).
  void open_rt_plan(const QString& path);
  void open_rt_struct(const QString& path);
  // Loads `description` in the background and makes it the scene; `then` runs after a success.
  // `fit_viewport`: resize the window so the view gets the description's viewport size.
  void load_description(const SceneDescription& description, const QString& what,
                        std::function<void()> then = {}, bool fit_viewport = false);
  bool save_scene(const QString& path);

 Q_SIGNALS:
  void loaded();  // a load finished (successfully or not)

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;

 private:
  void build_menus();
  void build_docks();
  void report_error(const QString& title, const QString& message);
  void update_title();
  void update_overlay();
  void show_frame_info(const FrameInfo& info);
  void open_recent(const RecentEntry& entry);
  void begin_load();
  void end_load();
  void choose_and_open();

  SceneModel* model_ = nullptr;
  RenderController* controller_ = nullptr;
  RenderView* view_ = nullptr;
  ClassificationPanel* classification_ = nullptr;
  SegmentationPanel* segmentation_ = nullptr;
  ObjectsPanel* objects_ = nullptr;
  RenderSettingsPanel* render_settings_ = nullptr;
  BeamsPanel* beams_ = nullptr;
  RecentFiles* recent_ = nullptr;
  QLabel* frame_label_ = nullptr;
  QLabel* progress_label_ = nullptr;
  QString last_error_;
  QPointer<QMessageBox> error_box_;
  int loads_ = 0;
};

}  // namespace rvx::gui
