#include "gui/objects_panel.h"

#include "gui/colours.h"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include <functional>

namespace rvx::gui {
namespace {

QDoubleSpinBox* spin(double lo, double hi, int decimals, const QString& suffix, double step) {
  auto* s = new QDoubleSpinBox;
  s->setRange(lo, hi);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  s->setSingleStep(step);
  s->setKeyboardTracking(false);
  return s;
}

}  // namespace

ObjectsPanel::ObjectsPanel(SceneModel* model, QWidget* parent) : QWidget(parent), model_(model) {
  auto* layout = new QVBoxLayout(this);
  list_ = new QListWidget;
  list_->setObjectName("objectList");
  layout->addWidget(list_, 1);
  auto* buttons = new QHBoxLayout;
  auto* add_mesh = new QPushButton(tr("Add mesh…"));
  auto* add_sphere = new QPushButton(tr("Add sphere"));
  remove_ = new QPushButton(tr("Remove"));
  buttons->addWidget(add_mesh);
  buttons->addWidget(add_sphere);
  buttons->addStretch(1);
  buttons->addWidget(remove_);
  layout->addLayout(buttons);

  details_ = new QWidget;
  auto* form = new QFormLayout(details_);
  form->setContentsMargins(0, 0, 0, 0);
  colour_ = new QPushButton;
  colour_->setObjectName("objectColour");
  opacity_ = spin(0.0, 1.0, 2, QString(), 0.05);
  opacity_->setObjectName("objectOpacity");
  auto* look = new QHBoxLayout;
  look->addWidget(colour_);
  look->addWidget(new QLabel(tr("Opacity")));
  look->addWidget(opacity_, 1);
  form->addRow(tr("Colour"), look);
  radius_ = spin(0.01, 1e4, 2, " mm", 1.0);
  radius_->setObjectName("sphereRadius");
  form->addRow(tr("Radius"), radius_);
  const char* axes[3] = {"x", "y", "z"};
  auto* pos = new QHBoxLayout;
  auto* rot = new QHBoxLayout;
  for (int a = 0; a < 3; ++a) {
    translate_[std::size_t(a)] = spin(-1e5, 1e5, 1, " mm", 1.0);
    translate_[std::size_t(a)]->setObjectName(QString("position_") + axes[a]);
    translate_[std::size_t(a)]->setToolTip(tr("%1 in patient LPS mm (x: toward the patient's left, y: posterior, "
                                              "z: superior)").arg(axes[a]));
    rotate_[std::size_t(a)] = spin(-360.0, 360.0, 1, "°", 5.0);
    rotate_[std::size_t(a)]->setToolTip(tr("Rotation about %1, applied x, then y, then z").arg(axes[a]));
    pos->addWidget(translate_[std::size_t(a)]);
    rot->addWidget(rotate_[std::size_t(a)]);
  }
  form->addRow(tr("Position"), pos);
  form->addRow(tr("Rotation"), rot);
  scale_ = spin(1e-3, 1e3, 3, QString(), 0.05);
  form->addRow(tr("Scale"), scale_);
  layout->addWidget(details_);

  connect(add_mesh, &QPushButton::clicked, this, &ObjectsPanel::addMeshRequested);
  connect(add_sphere, &QPushButton::clicked, this, &ObjectsPanel::add_sphere);
  connect(remove_, &QPushButton::clicked, this, [this] {
    const int row = list_->currentRow();
    if (row >= 0) model_->remove_object(std::size_t(row));
  });
  connect(list_, &QListWidget::currentRowChanged, this, &ObjectsPanel::show_selected);
  connect(list_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    if (refreshing_) return;
    const int row = list_->row(item);
    const bool visible = item->checkState() == Qt::Checked;
    if (row >= 0 && std::size_t(row) < model_->description().objects.size() &&
        model_->description().objects[std::size_t(row)].visible != visible) {
      SceneObject o = model_->description().objects[std::size_t(row)];
      o.visible = visible;
      model_->set_object(std::size_t(row), o);
    }
  });
  connect(colour_, &QPushButton::clicked, this, [this] {
    const int row = list_->currentRow();
    if (row < 0) return;
    const glm::vec3 c = model_->description().objects[std::size_t(row)].color.value_or(glm::vec3(0.9f));
    if (const auto chosen = pick_colour(c, this, tr("Object colour")))
      edit_selected([&](SceneObject& o) { o.color = *chosen; });
  });
  connect(opacity_, &QDoubleSpinBox::valueChanged, this,
          [this](double a) { edit_selected([&](SceneObject& o) { o.opacity = float(a); }); });
  connect(radius_, &QDoubleSpinBox::valueChanged, this, [this](double r) {
    // A sphere's radius is its scale: its triangles stay those of the unit it was made with.
    edit_selected([&](SceneObject& o) { o.placement.scale = glm::dvec3(r / o.radius_mm); });
  });
  for (int a = 0; a < 3; ++a) {
    connect(translate_[std::size_t(a)], &QDoubleSpinBox::valueChanged, this,
            [this, a](double v) { edit_selected([&](SceneObject& o) { o.placement.translate_mm[a] = v; }); });
    connect(rotate_[std::size_t(a)], &QDoubleSpinBox::valueChanged, this,
            [this, a](double v) { edit_selected([&](SceneObject& o) { o.placement.rotate_deg[a] = v; }); });
  }
  connect(scale_, &QDoubleSpinBox::valueChanged, this,
          [this](double k) { edit_selected([&](SceneObject& o) { o.placement.scale = glm::dvec3(k); }); });
  connect(model_, &SceneModel::changed, this, &ObjectsPanel::refresh);
  refresh(kAll);
}

void ObjectsPanel::refresh(unsigned parts) {
  if (!(parts & kObjects)) return;
  refreshing_ = true;
  const int keep = list_->currentRow();
  {
    const QSignalBlocker block(list_);
    list_->clear();
    for (const auto& o : model_->description().objects) {
      auto* item = new QListWidgetItem(swatch(o.color.value_or(glm::vec3(0.9f))), QString::fromStdString(o.name));
      item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
      item->setCheckState(o.visible ? Qt::Checked : Qt::Unchecked);
      item->setToolTip(o.shape == SceneObject::Shape::file ? QString::fromStdString(o.path) : QString());
      list_->addItem(item);
    }
    const int n = list_->count();
    list_->setCurrentRow(n == 0 ? -1 : std::clamp(keep < 0 ? n - 1 : keep, 0, n - 1));
  }
  refreshing_ = false;
  show_selected();
}

void ObjectsPanel::show_selected() {
  const int row = list_->currentRow();
  const auto& objects = model_->description().objects;
  const bool any = row >= 0 && std::size_t(row) < objects.size();
  details_->setEnabled(any);
  remove_->setEnabled(any);
  if (!any) return;
  const SceneObject& o = objects[std::size_t(row)];
  refreshing_ = true;
  std::vector<QSignalBlocker> blocks;
  for (QObject* w : std::initializer_list<QObject*>{opacity_, radius_, scale_, translate_[0], translate_[1],
                                                    translate_[2], rotate_[0], rotate_[1], rotate_[2]})
    blocks.emplace_back(w);
  const glm::vec3 c = o.color.value_or(glm::vec3(0.9f));
  colour_->setIcon(swatch(c));
  colour_->setText(to_qcolor(c).name());
  opacity_->setValue(o.opacity.value_or(1.f));
  const bool sphere = o.shape == SceneObject::Shape::sphere;
  radius_->setEnabled(sphere);
  radius_->setValue(sphere ? o.radius_mm * o.placement.scale.x : 0.0);
  scale_->setEnabled(!sphere);
  scale_->setValue(o.placement.scale.x);
  for (int a = 0; a < 3; ++a) {
    translate_[std::size_t(a)]->setValue(o.placement.translate_mm[a]);
    rotate_[std::size_t(a)]->setValue(o.placement.rotate_deg[a]);
  }
  refreshing_ = false;
}

void ObjectsPanel::edit_selected(const std::function<void(SceneObject&)>& change) {
  if (refreshing_) return;
  const int row = list_->currentRow();
  const auto& objects = model_->description().objects;
  if (row < 0 || std::size_t(row) >= objects.size()) return;
  SceneObject o = objects[std::size_t(row)];
  change(o);
  model_->set_object(std::size_t(row), o);
}

void ObjectsPanel::add_sphere() {
  SceneObject o;
  o.shape = SceneObject::Shape::sphere;
  o.radius_mm = 10.0;
  o.name = "sphere";
  o.color = glm::vec3(1.f, 0.55f, 0.2f);
  o.opacity = 0.5f;
  // At the centre of the volume, where a target usually is.
  if (model_->volume_info().present) o.placement.translate_mm = model_->volume_info().geometry.world_center();
  model_->add_object(o, std::make_shared<const TriangleMesh>(make_sphere_object(o.radius_mm)));
}

}  // namespace rvx::gui
