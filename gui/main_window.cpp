#include "gui/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QLocale>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QStatusBar>
#include <QUrl>

#include <filesystem>
#include <memory>

#include "cli/scene_job.h"
#include "gui/background_task.h"
#include "gui/beams_panel.h"
#include "gui/classification_panel.h"
#include "gui/dicom_browser.h"
#include "gui/export_dialog.h"
#include "gui/objects_panel.h"
#include "gui/render_settings_panel.h"
#include "gui/segmentation_panel.h"
#include "io/dicom_series.h"
#include "io/file_types.h"
#include "io/scene_file.h"
#include "io/scene_loader.h"

namespace rvx::gui {
namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }
std::string s(const QString& q) { return q.toStdString(); }

QString volume_filter() { return QObject::tr("Volumes (*.nii *.nii.gz *.mha *.mhd *.dcm);;All files (*)"); }
QString mesh_filter() { return QObject::tr("Meshes (*.off *.obj *.stl *.ply);;All files (*)"); }
QString scene_filter() { return QObject::tr("RenderVox scenes (*.rvxscene);;All files (*)"); }

QString count(std::uint64_t n) { return QLocale::system().toString(qulonglong(n)); }

}  // namespace

MainWindow::MainWindow() {
  setWindowTitle("RenderVox");
  setAcceptDrops(true);
  model_ = new SceneModel(this);
  controller_ = new RenderController(model_, this);
  view_ = new RenderView(model_, controller_, this);
  setCentralWidget(view_);
  recent_ = new RecentFiles(this);
  build_docks();
  build_menus();

  frame_label_ = new QLabel;
  frame_label_->setObjectName("frameStats");
  progress_label_ = new QLabel;
  statusBar()->addPermanentWidget(progress_label_);
  statusBar()->addPermanentWidget(frame_label_);
  statusBar()->showMessage(tr("Open a CT or MR (File > Open, or drop a DICOM folder or a NIfTI file here)"));

  connect(view_, &RenderView::framePainted, this, [this](const FrameInfo& info, double) { show_frame_info(info); });
  connect(controller_, &RenderController::viewFailed, this,
          [this](const QString& m) { statusBar()->showMessage(tr("Cannot render: %1").arg(m)); });
  connect(view_, &RenderView::windowLevelChanged, this, [this](double w, double l) {
    OverlayContent c = view_->overlay_content();
    c.status = tr("W %1  L %2").arg(w, 0, 'f', 0).arg(l, 0, 'f', 0);
    view_->set_overlay_content(c);
  });
  connect(model_, &SceneModel::changed, this, [this](unsigned parts) {
    if (parts & (kVolume | kClassification | kLabels)) update_overlay();
    update_title();
  });
  connect(recent_, &RecentFiles::triggered, this, &MainWindow::open_recent);
  update_overlay();
  resize(1280, 800);
}

MainWindow::~MainWindow() {
  // The view and the panels observe the model and post to the controller: they go first, then the
  // controller's worker stops, then the model.
  for (QDockWidget* d : findChildren<QDockWidget*>()) delete d;
  delete view_;
  delete controller_;
}

void MainWindow::build_docks() {
  setDockNestingEnabled(true);
  auto dock = [&](QWidget* w, const QString& title, const char* name) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(w);
    d->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable | QDockWidget::DockWidgetClosable);
    addDockWidget(Qt::RightDockWidgetArea, d);
    return d;
  };
  classification_ = new ClassificationPanel(model_);
  segmentation_ = new SegmentationPanel(model_);
  objects_ = new ObjectsPanel(model_);
  render_settings_ = new RenderSettingsPanel(model_);
  beams_ = new BeamsPanel(model_);
  QDockWidget* c = dock(classification_, tr("Classification"), "classificationDock");
  QDockWidget* seg = dock(segmentation_, tr("Segmentation"), "segmentationDock");
  QDockWidget* obj = dock(objects_, tr("Objects"), "objectsDock");
  QDockWidget* rs = dock(render_settings_, tr("Render settings"), "renderSettingsDock");
  QDockWidget* beams = dock(beams_, tr("Beams"), "beamsDock");
  splitDockWidget(c, seg, Qt::Vertical);
  tabifyDockWidget(seg, obj);
  tabifyDockWidget(obj, beams);
  tabifyDockWidget(beams, rs);
  connect(beams_, &BeamsPanel::openPlanRequested, this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open RT Plan"), QString(), tr("DICOM RT Plan (*.dcm);;All files (*)"));
    if (!p.isEmpty()) open_rt_plan(p);
  });
  seg->raise();
  resizeDocks({c}, {380}, Qt::Horizontal);
  connect(segmentation_, &SegmentationPanel::openLabelsRequested, this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open label volume"), QString(), volume_filter());
    if (!p.isEmpty()) open_labels(p);
  });
  connect(objects_, &ObjectsPanel::addMeshRequested, this, [this] {
    const QStringList p = QFileDialog::getOpenFileNames(this, tr("Add meshes"), QString(), mesh_filter());
    if (!p.isEmpty()) add_meshes(p);
  });
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open…"), QKeySequence::Open, this, &MainWindow::choose_and_open);
  file->addAction(tr("Open &DICOM Folder…"), QKeySequence(tr("Ctrl+Shift+O")), this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, tr("Open DICOM folder"));
    if (!d.isEmpty()) open_dicom_folder(d);
  });
  file->addAction(tr("Open &Labels…"), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open label volume"), QString(), volume_filter());
    if (!p.isEmpty()) open_labels(p);
  });
  file->addAction(tr("Add &Meshes…"), QKeySequence(tr("Ctrl+M")), this, [this] {
    const QStringList p = QFileDialog::getOpenFileNames(this, tr("Add meshes"), QString(), mesh_filter());
    if (!p.isEmpty()) add_meshes(p);
  });
  file->addAction(tr("Open RT &Plan…"), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open RT Plan"), QString(), tr("DICOM RT Plan (*.dcm);;All files (*)"));
    if (!p.isEmpty()) open_rt_plan(p);
  });
  file->addAction(tr("Open RT S&tructure Set…"), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open RT Structure Set"), QString(),
                                                   tr("DICOM RT Structure Set (*.dcm);;All files (*)"));
    if (!p.isEmpty()) open_rt_struct(p);
  });
  file->addAction(tr("Open Demo Scene"), this, [this] {
    SceneRequest demo;
    demo.demo = true;
    SceneDescription d = *describe_request(demo);
    d.camera = model_->description().camera;
    load_description(d, tr("the demo scene"));
  });
  QMenu* recent = file->addMenu(tr("Open &Recent"));
  connect(recent, &QMenu::aboutToShow, this, [this, recent] { recent_->fill(recent); });
  file->addSeparator();
  file->addAction(tr("Open &Scene…"), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open scene"), QString(), scene_filter());
    if (!p.isEmpty()) open_scene_file(p);
  });
  file->addAction(tr("&Save Scene"), QKeySequence::Save, this, [this] {
    QString p = q(model_->file_path());
    if (p.isEmpty()) p = QFileDialog::getSaveFileName(this, tr("Save scene"), "scene.rvxscene", scene_filter());
    if (!p.isEmpty()) save_scene(p);
  });
  file->addAction(tr("Save Scene &As…"), QKeySequence::SaveAs, this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, tr("Save scene"), "scene.rvxscene", scene_filter());
    if (!p.isEmpty()) save_scene(p);
  });
  file->addSeparator();
  file->addAction(tr("&Export Image…"), QKeySequence(tr("Ctrl+E")), this, [this] {
    ExportDialog dialog(model_, controller_, this);
    dialog.exec();
  });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  const std::pair<const char*, std::pair<StandardView, const char*>> views[] = {
      {"&Anterior", {StandardView::anterior, "A"}},   {"&Posterior", {StandardView::posterior, "P"}},
      {"&Left", {StandardView::left, "L"}},           {"&Right", {StandardView::right, "R"}},
      {"&Superior", {StandardView::superior, "S"}},   {"&Inferior", {StandardView::inferior, "I"}}};
  for (const auto& [label, v] : views) {
    QAction* a = view->addAction(tr(label));
    a->setShortcut(QKeySequence(v.second));
    a->setShortcutContext(Qt::WindowShortcut);
    const StandardView which = v.first;
    connect(a, &QAction::triggered, this, [this, which] { view_->show_standard_view(which); });
  }
  view->addAction(tr("Reset View"), QKeySequence(Qt::Key_Home), view_, &RenderView::reset_view);
  view->addSeparator();
  QAction* wl = view->addAction(tr("Right Drag Adjusts Window/Level"));
  wl->setCheckable(true);
  wl->setChecked(true);
  wl->setToolTip(tr("Off: right drag zooms (Ctrl+right drag zooms either way)"));
  connect(wl, &QAction::toggled, view_, &RenderView::set_right_drag_window_level);
  QAction* labels = view->addAction(tr("Orientation Labels"));
  labels->setCheckable(true);
  labels->setChecked(true);
  connect(labels, &QAction::toggled, this, [this](bool on) {
    OverlayContent c = view_->overlay_content();
    c.orientation_labels = on;
    view_->set_overlay_content(c);
  });
  QAction* cube = view->addAction(tr("Orientation Cube"));
  cube->setCheckable(true);
  cube->setChecked(true);
  connect(cube, &QAction::toggled, this, [this](bool on) {
    OverlayContent c = view_->overlay_content();
    c.orientation_cube = on;
    view_->set_overlay_content(c);
  });
  view->addSeparator();
  for (QDockWidget* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("Mouse and Keys"), this, [this] {
    QMessageBox::information(
        this, tr("Mouse and keys"),
        tr("<table>"
           "<tr><td><b>Left drag</b></td><td>turn the view about the scene</td></tr>"
           "<tr><td><b>Middle drag</b></td><td>pan</td></tr>"
           "<tr><td><b>Right drag</b></td><td>window/level: horizontal width, vertical level</td></tr>"
           "<tr><td><b>Ctrl+right drag, wheel</b></td><td>zoom</td></tr>"
           "<tr><td><b>Arrows</b></td><td>turn 5°; Shift+arrows pan</td></tr>"
           "<tr><td><b>+ / −</b></td><td>zoom</td></tr>"
           "<tr><td><b>A P L R S I</b></td><td>anterior, posterior, left, right, superior, inferior view</td></tr>"
           "<tr><td><b>Home</b></td><td>reset the view</td></tr></table>"));
  });
  help->addAction(tr("About RenderVox"), this, [this] {
    QMessageBox::about(this, tr("About RenderVox"),
                       tr("<b>RenderVox</b><br>CT and MR volumes rendered together with implant, instrument and "
                          "beam meshes in one hybrid ray caster."));
  });
}

void MainWindow::report_error(const QString& title, const QString& message) {
  last_error_ = message;
  statusBar()->showMessage(message, 10000);
  if (error_box_) error_box_->close();
  // Not modal-blocking: the error is read while the scene stays usable.
  auto* box = new QMessageBox(QMessageBox::Warning, title, message, QMessageBox::Ok, this);
  box->setObjectName("errorDialog");
  box->setAttribute(Qt::WA_DeleteOnClose);
  error_box_ = box;
  box->open();
}

void MainWindow::begin_load() { ++loads_; }

void MainWindow::end_load() {
  --loads_;
  Q_EMIT loaded();
}

void MainWindow::update_title() {
  const auto& d = model_->description();
  QString name;
  if (!model_->file_path().empty()) name = QFileInfo(q(model_->file_path())).fileName();
  else if (!d.volume_path.empty()) name = QFileInfo(q(d.volume_path)).fileName();
  else if (d.demo) name = tr("demo");
  setWindowTitle(name.isEmpty() ? "RenderVox" : QString("%1%2 — RenderVox").arg(name, model_->modified() ? "*" : ""));
}

void MainWindow::update_overlay() {
  OverlayContent c = scene_annotation(*model_);
  const OverlayContent& old = view_->overlay_content();
  c.orientation_labels = old.orientation_labels;
  c.orientation_cube = old.orientation_cube;
  view_->set_overlay_content(c);
}

void MainWindow::show_frame_info(const FrameInfo& info) {
  if (info.kind == FrameInfo::Kind::full) {
    frame_label_->setText(tr("%1×%2  %3 ms  %4 rays  %5 ray×face tests  %6 intercepted faces")
                              .arg(info.width)
                              .arg(info.height)
                              .arg(info.render_ms, 0, 'f', 1)
                              .arg(count(info.rays), count(info.ray_face_tests), count(info.intercepted_faces)));
    progress_label_->clear();
    // The window/level readout goes once the drag is over.
    if (!view_->overlay_content().status.isEmpty()) {
      OverlayContent c = view_->overlay_content();
      c.status.clear();
      view_->set_overlay_content(c);
    }
  } else if (info.kind == FrameInfo::Kind::preview) {
    progress_label_->setText(tr("preview 1/%1: %2 ms").arg(info.preview_factor).arg(info.render_ms, 0, 'f', 1));
  } else {
    progress_label_->setText(tr("refining %1 %").arg(int(info.fraction_done * 100)));
  }
}

void MainWindow::choose_and_open() {
  const QString p = QFileDialog::getOpenFileName(
      this, tr("Open"), QString(),
      tr("Everything RenderVox opens (*.nii *.nii.gz *.mha *.mhd *.dcm *.rvxscene *.off *.obj *.stl *.ply);;") +
          volume_filter());
  if (!p.isEmpty()) open_path(p);
}

void MainWindow::open_path(const QString& path, bool as_labels) {
  const std::string p = s(path);
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) return open_dicom_folder(path);
  if (!std::filesystem::exists(p, ec)) return report_error(tr("Open"), tr("%1: file not found").arg(path));
  const std::string ext = file_extension(p);
  if (ext == kSceneFileExtension || ext == "json") return open_scene_file(path);
  if (is_mesh_extension(ext)) return add_meshes({path});
  if (is_itk_volume_extension(ext)) return as_labels ? open_labels(path) : open_volume_file(path);
  if (is_dicom_file(p)) {
    // An RT Plan or Structure Set joins the scene; an image opens its folder's series.
    const std::string modality = dicom_modality(p);
    if (modality == "RTPLAN") return open_rt_plan(path);
    if (modality == "RTSTRUCT") return open_rt_struct(path);
    return open_dicom_folder(QFileInfo(path).absolutePath());
  }
  report_error(tr("Open"), tr("%1: not a file RenderVox opens (DICOM, %2, a scene, or a mesh: .off, .obj, .stl, .ply)")
                               .arg(path, kItkVolumeExtensions));
}

void MainWindow::open_volume_file(const QString& path) {
  struct Out {
    Result<Volume> volume = Error{""};
    VolumeInfo info;
    ClassificationChoice classification;
  };
  auto out = std::make_shared<Out>();
  const std::string p = s(path);
  begin_load();
  BackgroundTask::start(
      this, tr("Opening %1").arg(path),
      [out, p](const LoadControl& control) {
        SceneDescription d;
        d.volume_path = p;
        out->volume = load_volume(d, &control);
        if (!out->volume) return;
        out->info = measure_volume(*out->volume, false, true);
        auto tf = resolve_classification(out->classification, out->info.defaults);
        if (!tf) out->volume = Error{tf.error()};
      },
      [this, out, path, p](bool) {
        if (!out->volume) {
          report_error(tr("Open volume"), q(out->volume.error()));
        } else {
          model_->replace_volume(std::move(out->volume.value()), out->info, p, {}, false, out->classification);
          model_->set_file_path({});
          recent_->add({"volume", path, {}});
          statusBar()->showMessage(tr("Opened %1").arg(path), 5000);
        }
        end_load();
      });
}

void MainWindow::open_dicom_folder(const QString& folder) {
  auto* browser = new DicomBrowser(folder, this);
  browser->setAttribute(Qt::WA_DeleteOnClose);
  connect(browser, &QDialog::accepted, this, [this, browser] {
    if (const DicomStack* s = browser->chosen()) load_dicom_stack(*s, browser->folder());
  });
  browser->open();
}

void MainWindow::load_dicom_stack(const DicomStack& stack, const QString& folder) {
  struct Out {
    Result<Volume> volume = Error{""};
    VolumeInfo info;
    ClassificationChoice classification;
  };
  auto out = std::make_shared<Out>();
  begin_load();
  BackgroundTask::start(
      this, tr("Loading series %1 (%2 images)").arg(q(stack.description.empty() ? stack.id : stack.description))
                .arg(stack.slices.size()),
      [out, stack](const LoadControl& control) {
        out->volume = rvx::load_dicom_stack(stack, &control);
        if (!out->volume) return;
        out->info = measure_volume(*out->volume, false, true);
        auto tf = resolve_classification(out->classification, out->info.defaults);
        if (!tf) out->volume = Error{tf.error()};
      },
      [this, out, folder, id = stack.id](bool) {
        if (!out->volume) {
          report_error(tr("Load DICOM series"), q(out->volume.error()));
        } else {
          model_->replace_volume(std::move(out->volume.value()), out->info, s(folder), id, false, out->classification);
          model_->set_file_path({});
          recent_->add({"dicom", folder, q(id)});
          statusBar()->showMessage(tr("Loaded series %1").arg(q(id)), 5000);
        }
        end_load();
      });
}

void MainWindow::open_labels(const QString& path) {
  const VolumeInfo& vi = model_->volume_info();
  if (!vi.present)
    return report_error(tr("Open labels"), tr("%1: a label volume needs an intensity volume; open the CT or MR first")
                                               .arg(path));
  struct Out {
    Result<LabelVolume> labels = Error{""};
    LabelsChoice choice;
  };
  auto out = std::make_shared<Out>();
  out->choice.path = s(path);
  begin_load();
  BackgroundTask::start(
      this, tr("Opening labels %1").arg(path),
      [out, grid = vi.geometry, lo = vi.lo, hi = vi.hi](const LoadControl&) {
        out->labels = load_labels(out->choice, grid, lo, hi);
      },
      [this, out, path](bool) {
        if (!out->labels) {
          report_error(tr("Open labels"), q(out->labels.error()));
        } else {
          model_->replace_labels(std::move(out->labels.value()), out->choice);
          recent_->add({"labels", path, {}});
          findChild<QDockWidget*>("segmentationDock")->raise();
        }
        end_load();
      });
}

void MainWindow::add_meshes(const QStringList& paths) {
  struct Out {
    std::vector<SceneObject> objects;
    std::vector<std::shared_ptr<const TriangleMesh>> geometry;
    QString error;
  };
  auto out = std::make_shared<Out>();
  std::vector<std::string> files;
  for (const QString& p : paths) files.push_back(s(p));
  begin_load();
  BackgroundTask::start(
      this, tr("Reading %1 mesh(es)").arg(paths.size()),
      [out, files](const LoadControl& control) {
        for (std::size_t i = 0; i < files.size(); ++i) {
          SceneObject o;
          o.path = files[i];
          auto mesh = load_object(o);
          if (!mesh) {
            out->error = q(mesh.error());
            return;
          }
          out->objects.push_back(o);
          out->geometry.push_back(std::make_shared<const TriangleMesh>(std::move(mesh.value())));
          control.report(double(i + 1) / double(files.size()), "reading meshes");
        }
      },
      [this, out, paths](bool) {
        // All or nothing: a bad file among several adds none of them.
        if (!out->error.isEmpty()) {
          report_error(tr("Add meshes"), out->error);
        } else {
          for (std::size_t i = 0; i < out->objects.size(); ++i) model_->add_object(out->objects[i], out->geometry[i]);
          for (const QString& p : paths) recent_->add({"mesh", p, {}});
          findChild<QDockWidget*>("objectsDock")->raise();
        }
        end_load();
      });
}

void MainWindow::open_scene_file(const QString& path) {
  auto read = read_scene_file(s(path));
  if (!read) return report_error(tr("Open scene"), q(read.error()));
  if (auto job = job_from_description(*read); !job)
    return report_error(tr("Open scene"), tr("%1: %2").arg(path, q(job.error())));
  load_description(
      *read, path,
      [this, path] {
        model_->set_file_path(s(path));
        recent_->add({"scene", path, {}});
        update_title();
      },
      /*fit_viewport=*/true);
}

void MainWindow::open_rt_plan(const QString& path) {
  SceneDescription d = model_->description();
  d.radiotherapy.rtplan_path = s(path);
  d.radiotherapy.beam_filter.clear();
  load_description(d, path, [this, path] {
    recent_->add({"rtplan", path, {}});
    findChild<QDockWidget*>("beamsDock")->raise();
  });
}

void MainWindow::open_rt_struct(const QString& path) {
  SceneDescription d = model_->description();
  d.radiotherapy.rtstruct_path = s(path);
  d.radiotherapy.roi_filter.clear();
  // As labels where the volume has none; surfaces beside a segmentation already shown.
  d.radiotherapy.rtstruct_surfaces = !d.labels.path.empty();
  load_description(d, path, [this, path] {
    recent_->add({"rtstruct", path, {}});
    findChild<QDockWidget*>("segmentationDock")->raise();
  });
}

void MainWindow::load_description(const SceneDescription& description, const QString& what, std::function<void()> then,
                                  bool fit_viewport) {
  struct Out {
    SceneDescription description;
    Result<LoadedScene> loaded = Error{""};
    VolumeInfo info;
  };
  auto out = std::make_shared<Out>();
  out->description = description;
  begin_load();
  BackgroundTask::start(
      this, tr("Opening %1").arg(what),
      [out](const LoadControl& control) {
        out->loaded = load_scene(out->description, &control);
        if (out->loaded && out->loaded->scene.volume)
          out->info = measure_volume(*out->loaded->scene.volume, out->description.demo && out->description.volume_path.empty(),
                                     !out->description.volume_path.empty());
      },
      [this, out, what, then, fit_viewport](bool) {
        if (!out->loaded) {
          report_error(tr("Open"), q(out->loaded.error()));
        } else {
          LoadedScene& l = *out->loaded;
          const Camera wanted = out->description.camera;
          model_->replace_scene(std::move(l.scene.volume), std::move(l.scene.labels), std::move(l.objects),
                                out->description, out->info, std::move(l.beams), std::move(l.rt_meshes));
          // A scene file asks for its viewport: the window grows or shrinks the view to it where it
          // can. The viewport is then what the view has.
          const double dpr = view_->devicePixelRatioF();
          const QSize want(int(wanted.width / dpr), int(wanted.height / dpr));
          if (fit_viewport && isVisible() && view_->size() != want && !isMaximized() && !isFullScreen())
            resize(size() + (want - view_->size()));
          model_->set_viewport(int(view_->width() * dpr), int(view_->height() * dpr));
          // The tabbed panel in front is the one for what the scene brings: its beams, else its
          // labels, else its objects.
          const SceneDescription& now = model_->description();
          const char* dock = !model_->beams().empty() ? "beamsDock"
                             : !now.labels.path.empty() || !now.radiotherapy.rtstruct_path.empty() ? "segmentationDock"
                             : !now.objects.empty() ? "objectsDock"
                                                    : "segmentationDock";
          if (auto* d = findChild<QDockWidget*>(dock)) d->raise();
          if (then) then();
          statusBar()->showMessage(tr("Opened %1").arg(what), 5000);
        }
        end_load();
      });
}

bool MainWindow::save_scene(const QString& path) {
  QString p = path;
  if (QFileInfo(p).suffix().isEmpty()) p += QString(".") + kSceneFileExtension;
  if (auto st = write_scene_file(s(p), model_->description()); !st) {
    report_error(tr("Save scene"), q(st.error()));
    return false;
  }
  model_->set_file_path(s(p));
  model_->set_modified(false);
  recent_->add({"scene", p, {}});
  update_title();
  statusBar()->showMessage(tr("Saved %1").arg(p), 5000);
  return true;
}

void MainWindow::open_recent(const RecentEntry& e) {
  if (e.kind == "dicom") {
    SceneDescription d = model_->description();
    d.demo = false;
    d.volume_path = s(e.path);
    d.series_uid = s(e.series);
    d.classification = {};
    d.labels = {};
    d.objects.clear();
    load_description(d, e.path);
  } else if (e.kind == "labels") {
    open_labels(e.path);
  } else {
    open_path(e.path);
  }
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList meshes;
  for (const QUrl& url : event->mimeData()->urls()) {
    if (!url.isLocalFile()) continue;
    const QString path = url.toLocalFile();
    if (is_mesh_extension(file_extension(s(path)))) {
      meshes << path;
      continue;
    }
    // A second NIfTI dropped on a volume is more often its segmentation: ask.
    bool as_labels = false;
    if (model_->volume_info().present && is_itk_volume_extension(file_extension(s(path)))) {
      QMessageBox ask(QMessageBox::Question, tr("Open"), tr("Open %1 as").arg(QFileInfo(path).fileName()),
                      QMessageBox::Cancel, this);
      QPushButton* vol = ask.addButton(tr("New volume"), QMessageBox::AcceptRole);
      QPushButton* lab = ask.addButton(tr("Labels of this volume"), QMessageBox::AcceptRole);
      ask.exec();
      if (ask.clickedButton() != vol && ask.clickedButton() != lab) continue;
      as_labels = ask.clickedButton() == lab;
    }
    open_path(path, as_labels);
  }
  if (!meshes.isEmpty()) add_meshes(meshes);
  event->acceptProposedAction();
}

void MainWindow::closeEvent(QCloseEvent* event) { QMainWindow::closeEvent(event); }

}  // namespace rvx::gui
