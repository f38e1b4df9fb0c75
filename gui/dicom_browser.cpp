#include "gui/dicom_browser.h"

#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QMetaObject>
#include <QPixmap>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "gui/overlay.h"
#include "scene/histogram.h"

namespace rvx::gui {
namespace {

enum Column { kPatient, kStudy, kSeries, kModality, kSize, kSpacing, kImages, kNotes, kColumns };
constexpr int kThumbnailPx = 192;

// A slice as a greyscale picture, windowed from the 1st to the 99th percentile of its values.
QImage slice_image(const Volume& slice) {
  const auto& g = slice.geometry;
  const Histogram h = volume_histogram(slice, 1024);
  const double lo = h.percentile(0.01), hi = std::max(h.percentile(0.99), lo + 1e-6);
  QImage img(g.dims.x, g.dims.y, QImage::Format_Grayscale8);
  for (int j = 0; j < g.dims.y; ++j) {
    uchar* row = img.scanLine(j);
    for (int i = 0; i < g.dims.x; ++i)
      row[i] = uchar(std::lround(std::clamp((slice.value(i, j, 0) - lo) / (hi - lo), 0.0, 1.0) * 255.0));
  }
  return img;
}

QString stack_size(const DicomStack& s) {
  return QString("%1 × %2 × %3").arg(s.columns).arg(s.rows).arg(s.slices.size());
}

QString stack_spacing(const DicomStack& s) {
  QString out = QString("%1 × %2").arg(s.column_spacing_mm, 0, 'g', 4).arg(s.row_spacing_mm, 0, 'g', 4);
  if (s.loadable() && s.geometry.dims.z > 1) out += QString(" × %1").arg(s.geometry.spacing_mm.z, 0, 'g', 4);
  return out + " mm";
}

}  // namespace

DicomBrowser::DicomBrowser(const QString& folder, QWidget* parent) : QDialog(parent), folder_(folder) {
  setWindowTitle(tr("DICOM series in %1").arg(folder));
  resize(980, 480);
  auto* layout = new QVBoxLayout(this);
  auto* scan_row = new QHBoxLayout;
  status_ = new QLabel(tr("Scanning %1 …").arg(folder));
  progress_ = new QProgressBar;
  progress_->setRange(0, 1000);
  cancel_scan_ = new QPushButton(tr("Cancel"));
  scan_row->addWidget(status_, 1);
  scan_row->addWidget(progress_);
  scan_row->addWidget(cancel_scan_);
  layout->addLayout(scan_row);

  auto* body = new QHBoxLayout;
  table_ = new QTableWidget(0, kColumns);
  table_->setObjectName("seriesTable");
  table_->setHorizontalHeaderLabels(
      {tr("Patient"), tr("Study"), tr("Series"), tr("Modality"), tr("Size"), tr("Spacing"), tr("Images"), tr("Notes")});
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(kNotes, QHeaderView::Stretch);
  body->addWidget(table_, 1);
  auto* side = new QVBoxLayout;
  thumbnail_ = new QLabel;
  thumbnail_->setFixedSize(kThumbnailPx, kThumbnailPx);
  thumbnail_->setAlignment(Qt::AlignCenter);
  thumbnail_->setStyleSheet("background: black; color: #aaa;");
  details_ = new QLabel;
  details_->setWordWrap(true);
  details_->setFixedWidth(kThumbnailPx);
  details_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  side->addWidget(thumbnail_);
  side->addWidget(details_, 1);
  body->addLayout(side);
  layout->addLayout(body, 1);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Cancel);
  load_ = buttons->addButton(tr("Load"), QDialogButtonBox::AcceptRole);
  load_->setEnabled(false);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(load_, &QPushButton::clicked, this, [this] { choose_row(table_->currentRow()); });
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int) { choose_row(row); });
  connect(table_, &QTableWidget::itemSelectionChanged, this, &DicomBrowser::selection_changed);
  connect(cancel_scan_, &QPushButton::clicked, this, [this] { cancel_ = true; });

  // The scan on its own thread; progress and the result come back queued.
  const std::string path = folder.toStdString();
  scan_thread_ = std::thread([this, path] {
    LoadControl control;
    control.cancel = &cancel_;
    control.progress = [this](double f, const std::string&) {
      QMetaObject::invokeMethod(progress_, [this, f] { progress_->setValue(int(f * 1000.0)); }, Qt::QueuedConnection);
    };
    auto result = std::make_shared<Result<DicomScan>>(scan_dicom(path, &control));
    QMetaObject::invokeMethod(this, [this, result] { scan_finished(std::move(*result)); }, Qt::QueuedConnection);
  });
}

DicomBrowser::~DicomBrowser() { stop_threads(); }

void DicomBrowser::stop_threads() {
  cancel_ = true;
  if (scan_thread_.joinable()) scan_thread_.join();
  if (thumbnail_thread_.joinable()) thumbnail_thread_.join();
}

void DicomBrowser::scan_finished(Result<DicomScan> scan) {
  scan_thread_.join();
  progress_->hide();
  cancel_scan_->hide();
  if (!scan) {
    status_->setText(QString::fromStdString(scan.error()));
    Q_EMIT scanned();
    return;
  }
  scan_ = std::move(scan.value());
  const auto& stacks = scan_->stacks;
  status_->setText(tr("%1: %2 series, %3 file(s) skipped")
                       .arg(folder_)
                       .arg(stacks.size())
                       .arg(scan_->skipped.size()));
  table_->setRowCount(int(stacks.size()));
  for (std::size_t i = 0; i < stacks.size(); ++i) {
    const DicomStack& s = stacks[i];
    const PatientStudy& ps = s.patient_study;
    QStringList notes;
    if (!s.problem.empty()) notes << tr("Cannot load: %1").arg(QString::fromStdString(s.problem));
    if (s.localizer) notes << tr("localizer");
    for (const auto& n : s.notes) notes << QString::fromStdString(n);
    const QString cells[kColumns] = {
        display_person_name(ps.patient_name) + (ps.patient_id.empty() ? "" : "  (" + QString::fromStdString(ps.patient_id) + ")"),
        display_date(ps.study_date) + (ps.study_description.empty() ? "" : "  " + QString::fromStdString(ps.study_description)),
        QString("#%1  %2").arg(s.series_number).arg(QString::fromStdString(s.description)),
        QString::fromStdString(s.modality),
        stack_size(s),
        stack_spacing(s),
        QString::number(s.slices.size()),
        notes.join("; ")};
    for (int c = 0; c < kColumns; ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      item->setToolTip(cells[c]);
      if (!s.loadable()) item->setForeground(QColor(200, 60, 60));
      table_->setItem(int(i), c, item);
    }
  }
  table_->resizeColumnsToContents();
  table_->horizontalHeader()->setSectionResizeMode(kNotes, QHeaderView::Stretch);
  // The first loadable stack selected: Enter loads the usual case, a single series.
  for (std::size_t i = 0; i < stacks.size(); ++i)
    if (stacks[i].loadable() && !stacks[i].localizer) {
      table_->selectRow(int(i));
      break;
    }
  Q_EMIT scanned();
}

void DicomBrowser::selection_changed() {
  const int row = table_->currentRow();
  if (!scan_ || row < 0 || std::size_t(row) >= scan_->stacks.size()) {
    load_->setEnabled(false);
    return;
  }
  const DicomStack& s = scan_->stacks[std::size_t(row)];
  load_->setEnabled(s.loadable() && !s.localizer);
  details_->setText(tr("<b>%1</b><br>%2<br>Series UID %3<br>%4 file(s)")
                        .arg(QString::fromStdString(s.description.empty() ? s.modality : s.description).toHtmlEscaped())
                        .arg(QString::fromStdString(s.patient_study.institution_name).toHtmlEscaped())
                        .arg(QString::fromStdString(s.id).toHtmlEscaped())
                        .arg(s.file_count));
  thumbnail_row_ = row;
  if (thumbnail_thread_.joinable()) return;  // the running one starts the next when done
  thumbnail_->setText(tr("loading…"));
  const DicomStack stack = s;
  thumbnail_thread_ = std::thread([this, row, stack] {
    auto slice = load_dicom_slice(stack, stack.slices.size() / 2);
    std::shared_ptr<Volume> v;
    QString error;
    if (slice) v = std::make_shared<Volume>(std::move(slice.value()));
    else error = QString::fromStdString(slice.error());
    QMetaObject::invokeMethod(this, [this, row, v, error] { show_thumbnail(row, v, error); }, Qt::QueuedConnection);
  });
}

void DicomBrowser::show_thumbnail(int row, std::shared_ptr<Volume> slice, QString error) {
  thumbnail_thread_.join();
  if (row != thumbnail_row_) {
    selection_changed();  // the selection moved on while this one decoded
    return;
  }
  if (!slice) {
    thumbnail_->setText(tr("no preview"));
    thumbnail_->setToolTip(error);
    return;
  }
  const QImage img = slice_image(*slice);
  // Square pixels: the slice's own aspect from its spacing.
  const double aspect = slice->geometry.spacing_mm.y * img.height() / (slice->geometry.spacing_mm.x * img.width());
  const QSize size = aspect >= 1.0 ? QSize(int(kThumbnailPx / aspect), kThumbnailPx) : QSize(kThumbnailPx, int(kThumbnailPx * aspect));
  thumbnail_->setPixmap(QPixmap::fromImage(img.scaled(size, Qt::IgnoreAspectRatio, Qt::SmoothTransformation)));
  thumbnail_->setToolTip(tr("Middle slice (%1 of %2)").arg(scan_->stacks[std::size_t(row)].slices.size() / 2 + 1)
                             .arg(scan_->stacks[std::size_t(row)].slices.size()));
}

void DicomBrowser::choose_row(int row) {
  if (!scan_ || row < 0 || std::size_t(row) >= scan_->stacks.size()) return;
  const DicomStack& s = scan_->stacks[std::size_t(row)];
  if (!s.loadable() || s.localizer) return;
  chosen_ = row;
  accept();
}

const DicomStack* DicomBrowser::chosen() const {
  if (!scan_ || chosen_ < 0) return nullptr;
  return &scan_->stacks[std::size_t(chosen_)];
}

}  // namespace rvx::gui
