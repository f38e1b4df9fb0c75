#include "gui/classification_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "gui/transfer_function_editor.h"
#include "io/scene_loader.h"
#include "io/transfer_function_io.h"

namespace rvx::gui {

ClassificationPanel::ClassificationPanel(SceneModel* model, QWidget* parent) : QWidget(parent), model_(model) {
  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  presets_ = new QComboBox;
  presets_->setObjectName("presets");
  presets_->addItem(tr("Automatic"), QString());
  for (const auto& name : preset_names()) presets_->addItem(QString::fromStdString(name), QString::fromStdString(name));
  presets_->setToolTip(tr("Built-in tables: CT presets in HU, MR presets on the volume's range"));
  top->addWidget(new QLabel(tr("Preset")));
  top->addWidget(presets_, 1);
  layout->addLayout(top);
  name_ = new QLabel;
  name_->setObjectName("classificationName");
  layout->addWidget(name_);

  editor_ = new TransferFunctionEditor;
  editor_->setObjectName("transferFunctionEditor");
  layout->addWidget(editor_, 1);

  auto* form = new QFormLayout;
  window_ = new QDoubleSpinBox;
  level_ = new QDoubleSpinBox;
  for (auto* s : {window_, level_}) {
    s->setRange(-1e7, 1e7);
    s->setDecimals(1);
    s->setKeyboardTracking(false);
  }
  window_->setMinimum(1e-3);
  window_->setToolTip(tr("Width of the table's value range (right-drag in the view: horizontal)"));
  level_->setToolTip(tr("Centre of the table's value range (right-drag in the view: vertical)"));
  auto* wl = new QHBoxLayout;
  wl->addWidget(new QLabel(tr("W")));
  wl->addWidget(window_, 1);
  wl->addWidget(new QLabel(tr("L")));
  wl->addWidget(level_, 1);
  form->addRow(tr("Window/level"), wl);
  unit_distance_ = new QDoubleSpinBox;
  unit_distance_->setObjectName("unitDistance");
  unit_distance_->setRange(0.01, 1000.0);
  unit_distance_->setDecimals(2);
  unit_distance_->setSuffix(" mm");
  unit_distance_->setKeyboardTracking(false);
  unit_distance_->setToolTip(tr("The opacities are those of this thickness of material"));
  form->addRow(tr("Opacity unit distance"), unit_distance_);
  shading_ = new QCheckBox(tr("Shading (gradient Phong)"));
  shading_->setObjectName("shading");
  form->addRow(shading_);
  layout->addLayout(form);

  auto* buttons = new QHBoxLayout;
  auto* load = new QPushButton(tr("Load table…"));
  auto* save = new QPushButton(tr("Save table…"));
  buttons->addWidget(load);
  buttons->addWidget(save);
  layout->addLayout(buttons);

  connect(editor_, &TransferFunctionEditor::tableEdited, this,
          [this](const TransferFunction& tf) { model_->set_classification_table(tf); });
  connect(presets_, &QComboBox::activated, this, &ClassificationPanel::choose_preset);
  connect(window_, &QDoubleSpinBox::valueChanged, this, &ClassificationPanel::set_window_level);
  connect(level_, &QDoubleSpinBox::valueChanged, this, &ClassificationPanel::set_window_level);
  connect(unit_distance_, &QDoubleSpinBox::valueChanged, this, [this](double mm) {
    if (refreshing_ || !model_->description().classification.table) return;
    TransferFunction tf = *model_->description().classification.table;
    tf.opacity_unit_distance_mm = mm;
    model_->set_classification_table(tf);
  });
  connect(shading_, &QCheckBox::toggled, this, [this](bool on) {
    if (refreshing_) return;
    RenderChoices r = model_->description().render;
    r.shading = on;
    model_->set_render(r);
  });
  connect(load, &QPushButton::clicked, this, &ClassificationPanel::load_table);
  connect(save, &QPushButton::clicked, this, &ClassificationPanel::save_table);
  connect(model_, &SceneModel::changed, this, &ClassificationPanel::refresh);
  refresh(kAll);
}

void ClassificationPanel::refresh(unsigned parts) {
  if (!(parts & (kClassification | kVolume | kRender))) return;
  refreshing_ = true;
  const auto& d = model_->description();
  if (parts & kVolume) editor_->set_histogram(model_->volume_info().histogram);
  const TransferFunction tf = d.classification.table.value_or(TransferFunction{});
  editor_->set_table(tf);
  name_->setText(tr("Table: %1").arg(QString::fromStdString(d.classification.display_name())));
  {
    const QSignalBlocker b1(window_), b2(level_), b3(unit_distance_), b4(shading_), b5(presets_);
    if (!tf.points.empty()) {
      window_->setValue(tf.points.back().value - tf.points.front().value);
      level_->setValue(0.5 * (tf.points.front().value + tf.points.back().value));
    }
    unit_distance_->setValue(tf.opacity_unit_distance_mm);
    shading_->setChecked(d.render.shading);
    const int at = presets_->findData(QString::fromStdString(d.classification.source));
    presets_->setCurrentIndex(at >= 0 ? at : 0);
  }
  setEnabled(model_->volume_info().present);
  refreshing_ = false;
}

void ClassificationPanel::choose_preset(int index) {
  ClassificationChoice choice;
  choice.source = presets_->itemData(index).toString().toStdString();
  auto table = resolve_classification(choice, model_->volume_info().defaults);
  if (!table) {
    QMessageBox::warning(this, tr("Classification"), QString::fromStdString(table.error()));
    return;
  }
  model_->set_classification(choice);
}

void ClassificationPanel::set_window_level() {
  if (refreshing_ || !model_->description().classification.table) return;
  model_->set_classification_table(
      apply_window_level(*model_->description().classification.table, window_->value(), level_->value()));
}

void ClassificationPanel::load_table() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Load classification table"), QString(),
                                                    tr("Classification tables (*.json)"));
  if (path.isEmpty()) return;
  ClassificationChoice choice;
  choice.source = path.toStdString();
  auto table = resolve_classification(choice, model_->volume_info().defaults);
  if (!table) {
    QMessageBox::warning(this, tr("Load classification table"), QString::fromStdString(table.error()));
    return;
  }
  model_->set_classification(choice);
}

void ClassificationPanel::save_table() {
  const auto& table = model_->description().classification.table;
  if (!table) return;
  QString path = QFileDialog::getSaveFileName(this, tr("Save classification table"), QString(),
                                              tr("Classification tables (*.json)"));
  if (path.isEmpty()) return;
  if (!path.endsWith(".json")) path += ".json";
  if (auto st = write_transfer_function(path.toStdString(), *table); !st)
    QMessageBox::warning(this, tr("Save classification table"), QString::fromStdString(st.error()));
}

}  // namespace rvx::gui
