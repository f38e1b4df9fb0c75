#include "gui/segmentation_panel.h"

#include "gui/colours.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <functional>

namespace rvx::gui {
namespace {

QColor colour_of(const glm::vec4& rgba) { return to_qcolor(glm::vec3(rgba)); }

}  // namespace

SegmentationPanel::SegmentationPanel(SceneModel* model, QWidget* parent) : QWidget(parent), model_(model) {
  auto* layout = new QVBoxLayout(this);
  summary_ = new QLabel;
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  table_ = new QTableWidget(0, 5);
  table_->setObjectName("labelTable");
  table_->setHorizontalHeaderLabels({tr(""), tr("Value"), tr("Name"), tr("Opacity"), tr("Visible")});
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(kName, QHeaderView::Stretch);
  table_->horizontalHeader()->setSectionResizeMode(kColour, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(kValue, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(kVisible, QHeaderView::ResizeToContents);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_, 1);
  auto* buttons = new QHBoxLayout;
  auto* open = new QPushButton(tr("Open labels…"));
  auto* all = new QPushButton(tr("Show all"));
  auto* none = new QPushButton(tr("Hide all"));
  buttons->addWidget(open);
  buttons->addStretch(1);
  buttons->addWidget(all);
  buttons->addWidget(none);
  layout->addLayout(buttons);

  connect(open, &QPushButton::clicked, this, &SegmentationPanel::openLabelsRequested);
  connect(all, &QPushButton::clicked, this, [this] { set_all_visible(true); });
  connect(none, &QPushButton::clicked, this, [this] { set_all_visible(false); });
  connect(table_, &QTableWidget::cellChanged, this, &SegmentationPanel::cell_changed);
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int column) {
    if (column != kColour) return;
    const LabelTable& t = *model_->description().labels.table;
    const auto chosen = pick_colour(glm::vec3(t.labels[std::size_t(row)].rgba), this, tr("Label colour"));
    if (!chosen) return;
    edit_label(row, [&](LabelInfo& l) { l.rgba = glm::vec4(*chosen, l.rgba.a); });
  });
  connect(model_, &SceneModel::changed, this, &SegmentationPanel::refresh);
  refresh(kAll);
}

void SegmentationPanel::refresh(unsigned parts) {
  if (!(parts & (kLabels | kVolume))) return;
  refreshing_ = true;
  const QSignalBlocker block(table_);
  const auto& choice = model_->description().labels;
  const bool present = model_->labels_info().present && choice.table;
  if (!present) {
    table_->setRowCount(0);
    summary_->setText(model_->volume_info().present ? tr("No label volume. Open one (a segmentation or an atlas such "
                                                         "as aal.nii.gz) to colour regions.")
                                                    : tr("Open a volume first."));
    refreshing_ = false;
    return;
  }
  const LabelTable& t = *choice.table;
  summary_->setText(tr("%1 labels from %2").arg(t.labels.size()).arg(QString::fromStdString(choice.path)));
  if (table_->rowCount() != int(t.labels.size())) table_->setRowCount(int(t.labels.size()));
  for (std::size_t i = 0; i < t.labels.size(); ++i) {
    const LabelInfo& l = t.labels[i];
    const int row = int(i);
    auto* swatch = new QTableWidgetItem;
    swatch->setBackground(colour_of(l.rgba));
    swatch->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    swatch->setToolTip(tr("Double-click to change the colour"));
    table_->setItem(row, kColour, swatch);
    auto* value = new QTableWidgetItem(QString::number(l.value));
    value->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    table_->setItem(row, kValue, value);
    table_->setItem(row, kName, new QTableWidgetItem(QString::fromStdString(l.name)));
    auto* opacity = new QTableWidgetItem;
    opacity->setData(Qt::EditRole, double(l.rgba.a));
    opacity->setToolTip(l.transfer_function || l.use_scene_table ? tr("Classified by its own table")
                                                                 : tr("Opacity per unit distance, 0..1"));
    table_->setItem(row, kOpacity, opacity);
    auto* visible = new QTableWidgetItem;
    visible->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable | Qt::ItemIsSelectable);
    visible->setCheckState(l.visible ? Qt::Checked : Qt::Unchecked);
    table_->setItem(row, kVisible, visible);
  }
  refreshing_ = false;
}

void SegmentationPanel::edit_label(int row, const std::function<void(LabelInfo&)>& change) {
  const auto& current = model_->description().labels.table;
  if (!current || row < 0 || std::size_t(row) >= current->labels.size()) return;
  LabelTable t = *current;
  change(t.labels[std::size_t(row)]);
  model_->set_label_table(t);
}

void SegmentationPanel::cell_changed(int row, int column) {
  if (refreshing_) return;
  QTableWidgetItem* item = table_->item(row, column);
  if (!item) return;
  switch (column) {
    case kName: edit_label(row, [&](LabelInfo& l) { l.name = item->text().toStdString(); }); break;
    case kOpacity: {
      bool ok = false;
      const double a = item->data(Qt::EditRole).toDouble(&ok);
      if (ok) edit_label(row, [&](LabelInfo& l) { l.rgba.a = float(std::clamp(a, 0.0, 1.0)); });
      break;
    }
    case kVisible: edit_label(row, [&](LabelInfo& l) { l.visible = item->checkState() == Qt::Checked; }); break;
    default: break;
  }
}

void SegmentationPanel::set_all_visible(bool visible) {
  const auto& current = model_->description().labels.table;
  if (!current) return;
  LabelTable t = *current;
  for (auto& l : t.labels) l.visible = visible;
  model_->set_label_table(t);
}

}  // namespace rvx::gui
