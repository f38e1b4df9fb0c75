#include "gui/export_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QEventLoop>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressDialog>
#include <QPushButton>
#include <QSpinBox>

namespace rvx::gui {

ExportDialog::ExportDialog(SceneModel* model, RenderController* controller, QWidget* parent)
    : QDialog(parent), model_(model), controller_(controller) {
  setWindowTitle(tr("Export image"));
  auto* form = new QFormLayout(this);
  format_ = new QComboBox;
  format_->addItem(tr("PNG image"));
  format_->addItem(tr("DICOM Secondary Capture (new series in the source study)"));
  form->addRow(tr("Format"), format_);
  longest_ = new QSpinBox;
  longest_->setRange(16, 4096);
  longest_->setValue(2048);
  longest_->setSuffix(tr(" px (longest side, in the view's aspect)"));
  form->addRow(tr("Size"), longest_);
  annotate_ = new QCheckBox(tr("Burn in annotation: orientation, scale bar, patient, classification"));
  annotate_->setChecked(true);
  form->addRow(annotate_);
  anonymise_ = new QCheckBox(tr("Anonymise: show this label instead of the patient"));
  label_ = new QLineEdit(tr("anonymous"));
  label_->setEnabled(false);
  form->addRow(anonymise_, label_);
  auto* where = new QHBoxLayout;
  path_ = new QLineEdit(QDir::home().filePath("rendervox.png"));
  auto* browse = new QPushButton(tr("Browse…"));
  where->addWidget(path_, 1);
  where->addWidget(browse);
  form->addRow(tr("File"), where);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Cancel);
  buttons->addButton(tr("Export"), QDialogButtonBox::AcceptRole);
  form->addRow(buttons);

  connect(anonymise_, &QCheckBox::toggled, label_, &QLineEdit::setEnabled);
  connect(browse, &QPushButton::clicked, this, &ExportDialog::choose_path);
  connect(format_, &QComboBox::currentIndexChanged, this, [this](int i) {
    QString p = path_->text();
    const QString want = i == 0 ? ".png" : ".dcm";
    const int dot = p.lastIndexOf('.');
    if (dot > p.lastIndexOf('/')) p = p.left(dot);
    path_->setText(p + want);
  });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(buttons, &QDialogButtonBox::accepted, this, &ExportDialog::run);
}

void ExportDialog::choose_path() {
  const bool png = format_->currentIndex() == 0;
  const QString p = QFileDialog::getSaveFileName(this, tr("Export image"), path_->text(),
                                                 png ? tr("PNG images (*.png)") : tr("DICOM files (*.dcm)"));
  if (!p.isEmpty()) path_->setText(p);
}

void ExportDialog::run() {
  ExportRequest request;
  request.format = format_->currentIndex() == 0 ? ExportRequest::Format::png : ExportRequest::Format::dicom;
  request.path = path_->text().toStdString();
  const QString ext = request.format == ExportRequest::Format::png ? ".png" : ".dcm";
  if (!path_->text().endsWith(ext, Qt::CaseInsensitive)) request.path += ext.toStdString();
  const QSize size = export_size(model_->description().camera, longest_->value());
  request.width = size.width();
  request.height = size.height();
  request.annotate = annotate_->isChecked();
  if (anonymise_->isChecked()) request.anonymised_label = label_->text().isEmpty() ? tr("anonymous") : label_->text();

  auto* exporter = new ImageExporter(model_, controller_, this);
  QProgressDialog progress(tr("Rendering %1 × %2 …").arg(size.width()).arg(size.height()), tr("Cancel"), 0, 1000, this);
  progress.setWindowModality(Qt::WindowModal);
  progress.setMinimumDuration(0);
  connect(exporter, &ImageExporter::progress, &progress, [&](double f) { progress.setValue(int(f * 1000)); });
  connect(&progress, &QProgressDialog::canceled, exporter, &ImageExporter::cancel);
  bool ok = false;
  QString message;
  QEventLoop wait;
  connect(exporter, &ImageExporter::finished, &wait, [&](bool o, const QString& m) {
    ok = o;
    message = m;
    wait.quit();
  });
  exporter->start(request);
  progress.show();
  wait.exec();
  progress.hide();
  exporter->deleteLater();
  if (!ok) {
    if (!message.contains("cancelled")) QMessageBox::warning(this, tr("Export image"), message);
    return;
  }
  accept();
}

}  // namespace rvx::gui
