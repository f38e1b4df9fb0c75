#include "gui/render_settings_panel.h"

#include "gui/colours.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>

#include "render/caster.h"
#include "render/surface/methods.h"

namespace rvx::gui {

RenderSettingsPanel::RenderSettingsPanel(SceneModel* model, QWidget* parent) : QWidget(parent), model_(model) {
  auto* form = new QFormLayout(this);
  method_ = new QComboBox;
  method_->setObjectName("method");
  for (SurfaceMethod m : {SurfaceMethod::brute, SurfaceMethod::rects, SurfaceMethod::grid})
    method_->addItem(to_string(m), QString(to_string(m)));
  method_->setToolTip(tr("How a ray finds the faces it may cross; all three give the same image"));
  form->addRow(tr("Surface method"), method_);
  cells_ = new QSpinBox;
  cells_->setRange(0, 16777216);
  cells_->setSpecialValueText(tr("automatic"));
  cells_->setKeyboardTracking(false);
  form->addRow(tr("Grid cells"), cells_);
  intersect_ = new QComboBox;
  for (IntersectTest t : {IntersectTest::badouel, IntersectTest::watertight})
    intersect_->addItem(to_string(t), QString(to_string(t)));
  form->addRow(tr("Ray–triangle test"), intersect_);
  classify_ = new QComboBox;
  classify_->setObjectName("classify");
  for (SegmentClassification c : {SegmentClassification::automatic, SegmentClassification::point,
                                  SegmentClassification::preintegrated, SegmentClassification::adaptive})
    classify_->addItem(to_string(c), QString(to_string(c)));
  classify_->setToolTip(tr("auto: adaptive at 1 voxel for a table with a narrow band, point samples elsewhere"));
  form->addRow(tr("Classification"), classify_);
  projection_ = new QComboBox;
  projection_->setObjectName("projection");
  projection_->addItem(tr("parallel"));
  projection_->addItem(tr("perspective"));
  form->addRow(tr("Projection"), projection_);
  fov_ = new QDoubleSpinBox;
  fov_->setRange(1.0, 170.0);
  fov_->setSuffix("°");
  fov_->setKeyboardTracking(false);
  form->addRow(tr("Field of view"), fov_);
  step_ = new QDoubleSpinBox;
  step_->setRange(0.0, 100.0);
  step_->setDecimals(3);
  step_->setSingleStep(0.05);
  step_->setSuffix(" mm");
  step_->setSpecialValueText(tr("automatic (half a voxel)"));
  step_->setKeyboardTracking(false);
  form->addRow(tr("Sample step"), step_);
  ert_ = new QDoubleSpinBox;
  ert_->setRange(0.01, 1.0);
  ert_->setDecimals(3);
  ert_->setSingleStep(0.01);
  ert_->setKeyboardTracking(false);
  ert_->setToolTip(tr("Early ray termination at this opacity (1: off)"));
  form->addRow(tr("Early termination"), ert_);
  ess_ = new QCheckBox(tr("Empty-space skipping (same image, faster)"));
  form->addRow(ess_);
  opacity_correction_ = new QCheckBox(tr("Opacity correction at surfaces"));
  form->addRow(opacity_correction_);
  jitter_ = new QCheckBox(tr("Jittered sampling phase (no contour rings)"));
  jitter_->setToolTip(tr("Each pixel starts its samples at its own phase: the rings of a fixed phase become fine noise"));
  form->addRow(jitter_);
  refine_ = new QComboBox;
  refine_->addItem(tr("off (every ray cast)"), 0);
  refine_->addItem(tr("2 × 2 blocks"), 2);
  refine_->addItem(tr("4 × 4 blocks"), 4);
  refine_->setToolTip(tr("Fill blocks whose corner pixels agree by interpolation (faster; a feature narrower than a "
                         "block between agreeing corners is lost; mesh edges stay exact)"));
  form->addRow(tr("Image-space refinement"), refine_);
  refine_tolerance_ = new QDoubleSpinBox;
  refine_tolerance_->setRange(0.0, 255.0);
  refine_tolerance_->setDecimals(1);
  refine_tolerance_->setSingleStep(1.0);
  refine_tolerance_->setSuffix(tr(" levels"));
  refine_tolerance_->setKeyboardTracking(false);
  refine_tolerance_->setToolTip(tr("Largest difference of the corners, in 8-bit levels, that still lets a block be interpolated"));
  form->addRow(tr("Refinement tolerance"), refine_tolerance_);
  background_ = new QPushButton;
  form->addRow(tr("Background"), background_);

  for (QComboBox* c : {method_, intersect_, classify_, projection_, refine_})
    connect(c, &QComboBox::currentIndexChanged, this, &RenderSettingsPanel::store);
  connect(cells_, &QSpinBox::valueChanged, this, &RenderSettingsPanel::store);
  for (QDoubleSpinBox* s : {fov_, step_, ert_, refine_tolerance_}) connect(s, &QDoubleSpinBox::valueChanged, this, &RenderSettingsPanel::store);
  for (QCheckBox* c : {ess_, opacity_correction_, jitter_}) connect(c, &QCheckBox::toggled, this, &RenderSettingsPanel::store);
  connect(background_, &QPushButton::clicked, this, [this] {
    if (const auto chosen = pick_colour(model_->description().background, this, tr("Background")))
      model_->set_background(*chosen);
  });
  connect(model_, &SceneModel::changed, this, &RenderSettingsPanel::refresh);
  refresh(kAll);
}

void RenderSettingsPanel::refresh(unsigned parts) {
  if (!(parts & (kRender | kCamera | kBackground))) return;
  refreshing_ = true;
  const auto& d = model_->description();
  {
    const QSignalBlocker b1(method_), b2(cells_), b3(intersect_), b4(projection_), b5(fov_), b6(step_), b7(ert_),
        b8(ess_), b9(opacity_correction_), b10(classify_), b11(jitter_), b12(refine_), b13(refine_tolerance_);
    method_->setCurrentIndex(method_->findData(QString::fromStdString(d.render.method)));
    cells_->setValue(d.render.cells);
    cells_->setEnabled(d.render.method == "grid");
    intersect_->setCurrentIndex(intersect_->findData(QString::fromStdString(d.render.intersect)));
    classify_->setCurrentIndex(classify_->findData(QString::fromStdString(d.render.classify)));
    projection_->setCurrentIndex(d.camera.projection == Projection::parallel ? 0 : 1);
    fov_->setValue(d.camera.fov_deg);
    fov_->setEnabled(d.camera.projection == Projection::perspective);
    step_->setValue(d.render.step_mm);
    ert_->setValue(d.render.ert_threshold);
    ess_->setChecked(d.render.empty_space_skipping);
    opacity_correction_->setChecked(d.render.opacity_correction);
    jitter_->setChecked(d.render.jitter);
    refine_->setCurrentIndex(refine_->findData(d.render.refine_px));
    refine_tolerance_->setValue(d.render.refine_tolerance_levels);
    refine_tolerance_->setEnabled(d.render.refine_px != 0);
  }
  const QColor bg = to_qcolor(d.background);
  background_->setText(bg.name());
  QPixmap pm(14, 14);
  pm.fill(bg);
  background_->setIcon(QIcon(pm));
  refreshing_ = false;
}

void RenderSettingsPanel::store() {
  if (refreshing_) return;
  RenderChoices r = model_->description().render;
  r.method = method_->currentData().toString().toStdString();
  r.cells = cells_->value();
  r.intersect = intersect_->currentData().toString().toStdString();
  r.classify = classify_->currentData().toString().toStdString();
  r.step_mm = step_->value();
  r.ert_threshold = ert_->value();
  r.empty_space_skipping = ess_->isChecked();
  r.opacity_correction = opacity_correction_->isChecked();
  r.jitter = jitter_->isChecked();
  r.refine_px = refine_->currentData().toInt();
  r.refine_tolerance_levels = refine_tolerance_->value();
  Camera c = model_->description().camera;
  const Projection p = projection_->currentIndex() == 0 ? Projection::parallel : Projection::perspective;
  if (c.projection != p || c.fov_deg != fov_->value()) {
    c.projection = p;
    c.fov_deg = fov_->value();
    model_->set_camera(c);
  }
  if (!(r == model_->description().render)) model_->set_render(r);
}

}  // namespace rvx::gui
