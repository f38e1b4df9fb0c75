#include "gui/background_task.h"

#include <QMetaObject>
#include <QProgressDialog>
#include <QTimer>
#include <QWidget>

#include <chrono>

namespace rvx::gui {

BackgroundTask::BackgroundTask(QWidget* parent, const QString& title) : QObject(parent), parent_(parent), title_(title) {}

BackgroundTask::~BackgroundTask() {
  cancel_ = true;
  if (thread_.joinable()) thread_.join();
}

BackgroundTask* BackgroundTask::start(QWidget* parent, const QString& title,
                                      std::function<void(const LoadControl&)> work, std::function<void(bool)> done) {
  auto* task = new BackgroundTask(parent, title);
  task->done_ = std::move(done);
  task->control_.cancel = &task->cancel_;
  // Progress reaches the dialog at most every 50 ms (a series reports once per file).
  auto last = std::make_shared<std::atomic<std::int64_t>>(0);
  task->control_.progress = [task, last](double fraction, const std::string& stage) {
    const auto now = std::chrono::duration_cast<std::chrono::milliseconds>(
                         std::chrono::steady_clock::now().time_since_epoch()).count();
    if (now - last->load() < 50 && fraction < 1.0) return;
    last->store(now);
    const QString s = QString::fromStdString(stage);
    QMetaObject::invokeMethod(task, [task, fraction, s] { task->progress(fraction, s); }, Qt::QueuedConnection);
  };
  task->thread_ = std::thread([task, work = std::move(work)] {
    work(task->control_);
    QMetaObject::invokeMethod(task, [task] { task->finish(); }, Qt::QueuedConnection);
  });
  // The dialog only for what takes a while: a small file opens without a flash.
  QTimer::singleShot(300, task, [task] {
    if (task->dialog_ || task->finished_) return;
    task->dialog_ = new QProgressDialog(task->title_, QObject::tr("Cancel"), 0, 1000, task->parent_);
    task->dialog_->setWindowTitle(QObject::tr("RenderVox"));
    task->dialog_->setWindowModality(Qt::WindowModal);
    task->dialog_->setMinimumDuration(0);
    task->dialog_->setAutoClose(false);
    task->dialog_->setAutoReset(false);
    QObject::connect(task->dialog_, &QProgressDialog::canceled, task, [task] { task->cancel(); });
    task->dialog_->show();
  });
  return task;
}

void BackgroundTask::progress(double fraction, const QString& stage) {
  if (!dialog_) return;
  dialog_->setLabelText(title_ + "\n" + stage);
  dialog_->setValue(int(fraction * 1000.0));
}

void BackgroundTask::finish() {
  finished_ = true;
  thread_.join();
  if (dialog_) {
    dialog_->hide();
    dialog_->deleteLater();
    dialog_ = nullptr;
  }
  if (done_) done_(cancel_.load());
  Q_EMIT finished();
  deleteLater();
}

}  // namespace rvx::gui
