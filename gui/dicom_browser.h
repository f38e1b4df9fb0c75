#pragma once
// The series browser a DICOM folder opens: scans it on a background thread (progress, Cancel),
// then lists every stack with patient, study, series description, modality, dimensions, spacing,
// number of images and the loader's notes and refusals, and shows the selected stack's middle
// slice. Double-click (or Load) chooses a stack; refused stacks cannot be chosen.
#include <QDialog>

#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include "io/dicom_series.h"

class QDialogButtonBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace rvx::gui {

class DicomBrowser : public QDialog {
  Q_OBJECT
 public:
  explicit DicomBrowser(const QString& folder, QWidget* parent = nullptr);
  ~DicomBrowser() override;

  // After the dialog is accepted: the chosen stack and the folder it came from.
  const DicomStack* chosen() const;
  const QString& folder() const { return folder_; }
  // The scan's result (for tests): empty until it finished.
  const std::optional<DicomScan>& scan() const { return scan_; }
  QTableWidget* table() const { return table_; }
  void choose_row(int row);

 Q_SIGNALS:
  void scanned();

 private:
  void scan_finished(Result<DicomScan> scan);
  void selection_changed();
  void show_thumbnail(int row, std::shared_ptr<Volume> slice, QString error);
  void stop_threads();

  QString folder_;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* thumbnail_ = nullptr;
  QLabel* details_ = nullptr;
  QPushButton* load_ = nullptr;
  QPushButton* cancel_scan_ = nullptr;
  std::optional<DicomScan> scan_;
  int chosen_ = -1;
  std::atomic<bool> cancel_{false};
  std::thread scan_thread_;
  std::thread thumbnail_thread_;
  int thumbnail_row_ = -1;
};

}  // namespace rvx::gui
