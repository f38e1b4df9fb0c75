#pragma once
// Runs a long load (a DICOM series, a scene) on its own thread, so the window stays responsive:
// progress and Cancel in a dialog that appears when the work takes longer than a moment, the
// result handed to the UI thread when done.
#include <QObject>
#include <QString>

#include <atomic>
#include <functional>
#include <memory>
#include <thread>

#include "io/load_control.h"

class QProgressDialog;
class QWidget;

namespace rvx::gui {

class BackgroundTask : public QObject {
  Q_OBJECT
 public:
  // `work` runs on the task's thread; `done` on the UI thread afterwards (cancelled: the user
  // pressed Cancel; the work's own result tells whether it finished). The task deletes itself.
  static BackgroundTask* start(QWidget* parent, const QString& title, std::function<void(const LoadControl&)> work,
                               std::function<void(bool cancelled)> done);
  ~BackgroundTask() override;
  void cancel() { cancel_ = true; }

 Q_SIGNALS:
  void finished();

 private:
  BackgroundTask(QWidget* parent, const QString& title);
  void progress(double fraction, const QString& stage);
  void finish();

  QWidget* parent_;
  QString title_;
  QProgressDialog* dialog_ = nullptr;
  std::atomic<bool> cancel_{false};
  LoadControl control_;
  std::function<void(bool)> done_;
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace rvx::gui
