#include "gui/beams_panel.h"

#include "gui/colours.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>

namespace rvx::gui {
namespace {

// The style that gives `beam` its current look, every field set.
BeamStyle style_of(const Beam& beam) {
  BeamStyle s;
  s.color = beam.color;
  s.surface = beam.show_surface;
  s.surface_opacity = beam.surface_opacity;
  s.highlight = beam.highlight;
  s.tint_strength = beam.tint_strength;
  return s;
}

}  // namespace

BeamsPanel::BeamsPanel(SceneModel* model, QWidget* parent) : QWidget(parent), model_(model) {
  auto* layout = new QVBoxLayout(this);
  summary_ = new QLabel;
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  table_ = new QTableWidget(0, 7);
  table_->setObjectName("beamTable");
  table_->setHorizontalHeaderLabels({QString(), tr("Beam"), tr("Gantry"), tr("Couch"), tr("Surface"), tr("Highlight"),
                                     tr("Opacity")});
  table_->verticalHeader()->hide();
  // Every column as wide as its content (the colour swatch, angles and check boxes are narrow), so
  // the whole row fits the dock; the name takes what is left.
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(kName, QHeaderView::Stretch);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_, 1);
  auto* buttons = new QHBoxLayout;
  auto* open = new QPushButton(tr("Open RT Plan…"));
  buttons->addWidget(open);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  connect(open, &QPushButton::clicked, this, &BeamsPanel::openPlanRequested);
  connect(table_, &QTableWidget::cellChanged, this, &BeamsPanel::cell_changed);
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int column) {
    if (column != kColour) return;
    const auto& beams = model_->beams();
    if (row < 0 || std::size_t(row) >= beams.size()) return;
    const glm::vec3 c = beams[std::size_t(row)].color;
    if (const auto chosen = pick_colour(c, this, tr("Beam colour")))
      edit_beam(row, [&](BeamStyle& s) { s.color = *chosen; });
  });
  connect(model_, &SceneModel::changed, this, &BeamsPanel::refresh);
  refresh(kAll);
}

void BeamsPanel::refresh(unsigned parts) {
  if (!(parts & kBeams)) return;
  refreshing_ = true;
  const QSignalBlocker block(table_);
  const auto& beams = model_->beams();
  table_->setRowCount(int(beams.size()));
  for (std::size_t i = 0; i < beams.size(); ++i) {
    const Beam& b = beams[i];
    const int row = int(i);
    const BeamControlPoint& cp = b.control_points.front();
    auto* colour = new QTableWidgetItem(swatch(b.color), QString());
    colour->setFlags(Qt::ItemIsEnabled);
    colour->setToolTip(tr("Double-click to choose the colour"));
    table_->setItem(row, kColour, colour);
    auto* name = new QTableWidgetItem(QString("%1 %2").arg(b.number).arg(QString::fromStdString(b.name)));
    name->setFlags(Qt::ItemIsEnabled);
    name->setToolTip(QString::fromStdString(b.machine + (b.plan_label.empty() ? "" : " · plan " + b.plan_label) +
                                            " · " + b.radiation_type + " · SAD " + std::to_string(int(b.sad_mm)) + " mm"));
    table_->setItem(row, kName, name);
    for (auto [column, deg] : {std::pair{kGantry, cp.gantry_deg}, std::pair{kCouch, cp.couch_deg}}) {
      auto* a = new QTableWidgetItem(QString::number(deg, 'f', 1) + "°");
      a->setFlags(Qt::ItemIsEnabled);
      a->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(row, column, a);
    }
    for (auto [column, on] : {std::pair{kSurface, b.show_surface}, std::pair{kHighlight, b.highlight}}) {
      auto* c = new QTableWidgetItem;
      c->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable);
      c->setCheckState(on ? Qt::Checked : Qt::Unchecked);
      table_->setItem(row, column, c);
    }
    auto* opacity = new QDoubleSpinBox;
    opacity->setRange(0.0, 1.0);
    opacity->setDecimals(2);
    opacity->setSingleStep(0.05);
    opacity->setKeyboardTracking(false);
    opacity->setValue(b.surface_opacity);
    opacity->setToolTip(tr("Opacity of one crossing of the beam's surface"));
    connect(opacity, &QDoubleSpinBox::valueChanged, this, [this, row](double v) {
      if (!refreshing_) edit_beam(row, [&](BeamStyle& s) { s.surface_opacity = float(v); });
    });
    table_->setCellWidget(row, kOpacity, opacity);
  }
  const auto& rt = model_->description().radiotherapy;
  QString text;
  if (beams.empty()) text = tr("No beams. Open an RT Plan (File > Open RT Plan) on the planning CT.");
  else text = tr("%n beam(s)", "", int(beams.size()));
  if (!rt.rtplan_path.empty()) text += " · " + QString::fromStdString(rt.rtplan_path);
  summary_->setText(text);
  refreshing_ = false;
}

void BeamsPanel::cell_changed(int row, int column) {
  if (refreshing_) return;
  const QTableWidgetItem* item = table_->item(row, column);
  if (!item) return;
  const bool on = item->checkState() == Qt::Checked;
  if (column == kSurface) edit_beam(row, [&](BeamStyle& s) { s.surface = on; });
  if (column == kHighlight) edit_beam(row, [&](BeamStyle& s) { s.highlight = on; });
}

void BeamsPanel::edit_beam(int row, const std::function<void(BeamStyle&)>& change) {
  const auto& beams = model_->beams();
  if (row < 0 || std::size_t(row) >= beams.size()) return;
  BeamStyle style = style_of(beams[std::size_t(row)]);
  change(style);
  model_->set_beam_style(std::size_t(row), style);
}

}  // namespace rvx::gui
