// The application's window, driven as a user drives it (offscreen platform, QTest events): open
// the demo, change the method, edit the classification, hide a label, move a mesh, watch the
// progressive frames, cancel, save and reload a scene, export, and open a bad file.
#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QListWidget>
#include <QMessageBox>
#include <QMouseEvent>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTest>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "gui/beams_panel.h"
#include "gui/classification_panel.h"
#include "gui/dicom_browser.h"
#include "gui/image_export.h"
#include "gui/main_window.h"
#include "gui/objects_panel.h"
#include "gui/render_settings_panel.h"
#include "gui/segmentation_panel.h"
#include "gui/transfer_function_editor.h"
#include "dicom_test_writer.h"
#include "rt_test_writer.h"
#include "io/png.h"
#include "io/scene_loader.h"
#include "io/volume_io.h"
#include "scene/demo_scene.h"
#include "test_support.h"

namespace rvx::gui {
namespace {

namespace fs = std::filesystem;

bool wait_for(const std::function<bool()>& done, int ms = 60000) { return QTest::qWaitFor(done, ms); }

// The full frame answering the last request posted: what the view settles on.
QImage settle(MainWindow& w) {
  const std::uint64_t id = w.controller()->last_request();
  const bool ok = wait_for([&] {
    const FrameInfo& f = w.view()->frame_info();
    return !w.loading() && f.kind == FrameInfo::Kind::full && f.request >= id && !w.view()->frame().isNull();
  });
  EXPECT_TRUE(ok) << "no full frame arrived";
  return w.view()->frame();
}

std::size_t differing_pixels(const QImage& a, const QImage& b, int tolerance = 0) {
  if (a.size() != b.size()) return std::size_t(-1);
  const QImage x = a.convertToFormat(QImage::Format_RGB888), y = b.convertToFormat(QImage::Format_RGB888);
  std::size_t n = 0;
  for (int r = 0; r < x.height(); ++r)
    for (int c = 0; c < x.width(); ++c)
      for (int k = 0; k < 3; ++k)
        if (std::abs(int(x.constScanLine(r)[3 * c + k]) - int(y.constScanLine(r)[3 * c + k])) > tolerance) {
          ++n;
          break;
        }
  return n;
}

void send_mouse(QWidget* w, QEvent::Type type, const QPointF& at, Qt::MouseButton button, Qt::MouseButtons buttons) {
  QMouseEvent e(type, at, w->mapToGlobal(at), button, buttons, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

// A drag at a hand's pace: the event loop runs between the moves, as between real mouse events.
void drag(QWidget* w, QPointF from, QPointF to, Qt::MouseButton button = Qt::LeftButton) {
  send_mouse(w, QEvent::MouseButtonPress, from, button, button);
  for (int i = 1; i <= 4; ++i) {
    QTest::qWait(25);
    send_mouse(w, QEvent::MouseMove, from + (to - from) * (i / 4.0), Qt::NoButton, button);
  }
  QTest::qWait(25);
  send_mouse(w, QEvent::MouseButtonRelease, to, button, Qt::NoButton);
}

class Window : public ::testing::Test {
 protected:
  void SetUp() override {
    w_ = std::make_unique<MainWindow>();
    w_->view()->setFixedSize(160, 120);
    w_->show();
    SceneRequest request;
    request.demo = true;
    SceneDescription demo = *describe_request(request);
    w_->load_description(demo, "demo");
    ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
    ASSERT_TRUE(w_->last_error().isEmpty()) << w_->last_error().toStdString();
    first_ = settle(*w_);
  }
  void TearDown() override { w_.reset(); }
  // The window's image `shown` is the one rvx renders from the scene saved now (as `name`).
  void expect_rvx_renders_the_saved_scene(const std::string& name, const QImage& shown) {
    const std::string scene = dir_ + "/" + name + ".rvxscene", png = dir_ + "/" + name + ".png";
    ASSERT_TRUE(w_->save_scene(QString::fromStdString(scene)));
    ASSERT_EQ(std::system((std::string(RVX_RVX_EXE) + " render --scene " + scene + " -o " + png + " >/dev/null").c_str()), 0);
    auto rvx_image = read_png(png);
    ASSERT_TRUE(rvx_image.ok()) << rvx_image.error();
    const QImage from_rvx(rvx_image->rgb.data(), rvx_image->width, rvx_image->height, rvx_image->width * 3,
                          QImage::Format_RGB888);
    EXPECT_EQ(differing_pixels(from_rvx, shown), 0u) << name;
  }
  test::ScratchDir scratch_{"rvx_gui"};
  const std::string dir_ = scratch_.str();
  std::unique_ptr<MainWindow> w_;
  QImage first_;
};

TEST_F(Window, OpensTheDemo) {
  ASSERT_EQ(first_.size(), QSize(160, 120));
  const QColor centre = first_.pixelColor(80, 60), corner = first_.pixelColor(0, 0);
  EXPECT_GT(centre.red() + centre.green() + centre.blue(), 60);  // the phantom
  EXPECT_EQ(corner.red() + corner.green() + corner.blue(), 0);   // the background
  EXPECT_EQ(w_->model()->description().objects.size(), 1u);       // the instrument
  EXPECT_TRUE(w_->model()->volume_info().present);
  EXPECT_EQ(w_->model()->description().camera.width, 160);
}

TEST_F(Window, ChangingTheMethodKeepsTheImage) {
  QComboBox* method = w_->render_settings_panel()->method();
  for (const char* m : {"brute", "rects"}) {
    method->setCurrentIndex(method->findData(QString(m)));
    EXPECT_EQ(w_->model()->description().render.method, m);
    EXPECT_EQ(differing_pixels(settle(*w_), first_), 0u) << m;
  }
}

// The classification combo reaches the renderer: each method's window image is the one rvx renders
// from the saved scene, point sampling differs from the demo's auto (adaptive on its narrow tumour
// band), and auto again gives the first image back bit for bit.
TEST_F(Window, ClassificationMethodReachesTheRendererAndRvx) {
  QComboBox* classify = w_->render_settings_panel()->classify();
  ASSERT_EQ(classify->currentData().toString(), "auto");
  QImage point;
  for (const char* m : {"point", "preintegrated", "adaptive"}) {
    classify->setCurrentIndex(classify->findData(QString(m)));
    ASSERT_EQ(w_->model()->description().render.classify, m);
    const QImage shown = settle(*w_);
    if (std::string(m) == "point") point = shown;
    expect_rvx_renders_the_saved_scene(m, shown);
  }
  EXPECT_GT(differing_pixels(point, first_, 2), 20u);
  classify->setCurrentIndex(classify->findData(QString("auto")));
  EXPECT_EQ(differing_pixels(settle(*w_), first_), 0u);
}

// The jitter box and the refinement controls reach the renderer and the saved scene: each
// window image is the one rvx renders from the scene saved then; jitter off changes the demo's
// image (its phase), refinement changes it again; both back give the first image bit for bit.
TEST_F(Window, JitterAndRefinementReachTheRendererAndRvx) {
  RenderSettingsPanel* panel = w_->render_settings_panel();
  ASSERT_TRUE(panel->jitter()->isChecked());
  ASSERT_EQ(panel->refine()->currentData().toInt(), 0);
  EXPECT_FALSE(panel->refine_tolerance()->isEnabled());
  panel->jitter()->setChecked(false);
  EXPECT_FALSE(w_->model()->description().render.jitter);
  const QImage fixed_phase = settle(*w_);
  EXPECT_GT(differing_pixels(fixed_phase, first_), 100u) << differing_pixels(fixed_phase, first_);
  expect_rvx_renders_the_saved_scene("no_jitter", fixed_phase);

  panel->refine()->setCurrentIndex(panel->refine()->findData(4));
  panel->refine_tolerance()->setValue(12.0);
  EXPECT_TRUE(panel->refine_tolerance()->isEnabled());
  EXPECT_EQ(w_->model()->description().render.refine_px, 4);
  EXPECT_EQ(w_->model()->description().render.refine_tolerance_levels, 12.0);
  const QImage refined = settle(*w_);
  EXPECT_GT(differing_pixels(refined, fixed_phase), 100u) << differing_pixels(refined, fixed_phase);
  expect_rvx_renders_the_saved_scene("refined", refined);

  panel->refine()->setCurrentIndex(panel->refine()->findData(0));
  panel->jitter()->setChecked(true);
  EXPECT_EQ(differing_pixels(settle(*w_), first_), 0u);
}

TEST_F(Window, EditingAClassificationPointChangesTheImage) {
  TransferFunctionEditor* editor = w_->classification_panel()->editor();
  QApplication::processEvents();  // the dock's layout has placed the editor
  ASSERT_GT(editor->height(), 60);
  const auto before = *w_->model()->description().classification.table;
  // The tumour's point (125 HU, the most opaque): dragged down to nothing.
  std::size_t tumour = 0;
  for (std::size_t i = 0; i < before.points.size(); ++i)
    if (before.points[i].value == 125.0) tumour = i;
  const QPointF at = editor->point_position(tumour);
  drag(editor, at, QPointF(at.x(), editor->height() - 20.0));
  const auto after = *w_->model()->description().classification.table;
  EXPECT_LT(after.points[tumour].rgba.a, 0.01f);
  EXPECT_TRUE(w_->model()->description().classification.edited);
  EXPECT_GT(differing_pixels(settle(*w_), first_, 2), 20u);
  // A click on empty space adds a point; a right-click deletes it again.
  const std::size_t n = after.points.size();
  QTest::mouseClick(editor, Qt::LeftButton, {}, QPoint(editor->width() / 2 + 3, 30));
  ASSERT_EQ(w_->model()->description().classification.table->points.size(), n + 1);
  const auto added = editor->point_at(QPointF(editor->width() / 2 + 3, 30));
  ASSERT_TRUE(added);
  QTest::mouseClick(editor, Qt::RightButton, {}, editor->point_position(*added).toPoint());
  EXPECT_EQ(w_->model()->description().classification.table->points.size(), n);
}

TEST_F(Window, HidingALabelChangesTheImage) {
  // Labels on the demo's grid: the tumour (1) and a slab through the head (2).
  const Scene demo = make_demo_scene();
  DemoSceneInfo info;
  make_demo_scene(&info);
  Volume labels;
  labels.geometry = demo.volume->geometry;
  std::vector<std::uint8_t> v(labels.geometry.voxel_count(), 0);
  const auto& g = labels.geometry;
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const glm::dvec3 p = g.index_to_world({double(i), double(j), double(k)});
        if (glm::distance(p, info.tumour_center_mm) < info.tumour_radius_mm) v[g.linear_index(i, j, k)] = 1;
        else if (std::abs(p.z) < 10.0 && std::abs(p.x) < 50.0 && std::abs(p.y) < 60.0) v[g.linear_index(i, j, k)] = 2;
      }
  labels.voxels = std::move(v);
  const std::string path = dir_ + "/labels.nii.gz";
  ASSERT_TRUE(write_volume_file(path, labels).ok());
  w_->open_labels(QString::fromStdString(path));
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  ASSERT_TRUE(w_->last_error().isEmpty()) << w_->last_error().toStdString();
  QTableWidget* table = w_->segmentation_panel()->table();
  ASSERT_EQ(table->rowCount(), 2);
  const QImage shown = settle(*w_);
  EXPECT_GT(differing_pixels(shown, first_, 2), 20u);
  table->item(1, 4)->setCheckState(Qt::Unchecked);  // hide the slab
  EXPECT_FALSE(w_->model()->description().labels.table->labels[1].visible);
  const QImage hidden = settle(*w_);
  EXPECT_GT(differing_pixels(hidden, shown, 2), 20u);
}

TEST_F(Window, MovingAMeshChangesTheImage) {
  ObjectsPanel* objects = w_->objects_panel();
  ASSERT_EQ(objects->list()->count(), 1);
  objects->list()->setCurrentRow(0);
  QDoubleSpinBox* x = objects->position_field(0);
  x->setValue(x->value() + 40.0);
  EXPECT_DOUBLE_EQ(w_->model()->description().objects[0].placement.translate_mm.x, 40.0);
  EXPECT_GT(differing_pixels(settle(*w_), first_, 2), 20u);
  // Hidden: the instrument is gone from the image too.
  objects->list()->item(0)->setCheckState(Qt::Unchecked);
  EXPECT_FALSE(w_->model()->description().objects[0].visible);
  const QImage hidden = settle(*w_);
  EXPECT_GT(differing_pixels(hidden, first_, 2), 20u);
}

TEST_F(Window, ProgressiveFrameArrivesBeforeTheFullOne) {
  std::vector<FrameInfo> frames;
  QObject::connect(w_->controller(), &RenderController::frameReady, w_.get(),
                   [&](const QImage&, const FrameInfo& f) { frames.push_back(f); });
  Camera c = w_->model()->description().camera;
  c.azimuth_deg += 20.0;
  w_->model()->set_camera(c);
  settle(*w_);
  ASSERT_GE(frames.size(), 2u);
  EXPECT_EQ(frames.front().kind, FrameInfo::Kind::preview);
  EXPECT_LT(frames.front().width, 160);  // reduced
  EXPECT_EQ(frames.back().kind, FrameInfo::Kind::full);
  EXPECT_EQ(frames.back().width, 160);
  // A drag shows reduced frames only, and refines when the button is released.
  frames.clear();
  drag(w_->view(), QPointF(80, 60), QPointF(110, 70));
  settle(*w_);
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.front().kind, FrameInfo::Kind::preview);
  EXPECT_EQ(frames.back().kind, FrameInfo::Kind::full);
  EXPECT_NE(w_->model()->description().camera.azimuth_deg, c.azimuth_deg);
}

TEST_F(Window, ANewRequestCancelsTheFrameInFlight) {
  std::vector<FrameInfo> frames;
  QObject::connect(w_->controller(), &RenderController::frameReady, w_.get(),
                   [&](const QImage&, const FrameInfo& f) { frames.push_back(f); });
  // A slow frame: a large viewport, a fine step, shading.
  RenderChoices r = w_->model()->description().render;
  r.step_mm = 0.1;
  r.shading = true;
  w_->model()->set_render(r);
  w_->model()->set_viewport(1400, 1200);
  const std::uint64_t slow = w_->controller()->last_request();
  ASSERT_TRUE(wait_for([&] {
    return std::any_of(frames.begin(), frames.end(),
                       [&](const FrameInfo& f) { return f.request == slow && f.kind == FrameInfo::Kind::partial; });
  })) << "the slow frame never showed progress";
  w_->model()->set_viewport(160, 120);  // a new request while the slow one refines
  settle(*w_);
  for (const FrameInfo& f : frames) EXPECT_FALSE(f.request == slow && f.kind == FrameInfo::Kind::full);
}

TEST_F(Window, SavedSceneReloadsToTheSameImageAndRvxRendersItBitForBit) {
  Camera c = w_->model()->description().camera;
  c.azimuth_deg = 35.0;
  c.elevation_deg = 20.0;
  c.zoom = 1.4;
  w_->model()->set_camera(c);
  const QImage shown = settle(*w_);
  const std::string scene = dir_ + "/view.rvxscene";
  ASSERT_TRUE(w_->save_scene(QString::fromStdString(scene)));
  // rvx renders the file to the same pixels.
  const std::string png = dir_ + "/rvx.png";
  ASSERT_EQ(std::system((std::string(RVX_RVX_EXE) + " render --scene " + scene + " -o " + png + " >/dev/null").c_str()), 0);
  auto rvx_image = read_png(png);
  ASSERT_TRUE(rvx_image.ok()) << rvx_image.error();
  const QImage from_rvx(rvx_image->rgb.data(), rvx_image->width, rvx_image->height, rvx_image->width * 3,
                        QImage::Format_RGB888);
  EXPECT_EQ(differing_pixels(from_rvx, shown), 0u);
  // Something else, then the scene again.
  w_->model()->set_background({0.3f, 0.3f, 0.3f});
  EXPECT_GT(differing_pixels(settle(*w_), shown), 100u);
  w_->open_scene_file(QString::fromStdString(scene));
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  ASSERT_TRUE(w_->last_error().isEmpty()) << w_->last_error().toStdString();
  EXPECT_EQ(differing_pixels(settle(*w_), shown), 0u);
  EXPECT_EQ(w_->model()->file_path(), scene);
}

TEST_F(Window, ExportsAnnotatedPngAndSecondaryCapture) {
  ImageExporter exporter(w_->model(), w_->controller());
  bool ok = false, done = false;
  QString message;
  QObject::connect(&exporter, &ImageExporter::finished, [&](bool o, const QString& m) {
    ok = o;
    message = m;
    done = true;
  });
  auto run = [&](const ExportRequest& r) {
    done = false;
    exporter.start(r);
    EXPECT_TRUE(wait_for([&] { return done; }));
    EXPECT_TRUE(ok) << message.toStdString();
  };
  ExportRequest plain;
  plain.path = dir_ + "/plain.png";
  plain.width = 300;
  plain.height = 200;
  plain.annotate = false;
  run(plain);
  ExportRequest annotated = plain;
  annotated.path = dir_ + "/annotated.png";
  annotated.annotate = true;
  annotated.anonymised_label = "Case 12";
  run(annotated);
  auto a = read_png(plain.path), b = read_png(annotated.path);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->width, 300);
  EXPECT_EQ(a->height, 200);
  const QImage qa(a->rgb.data(), 300, 200, 900, QImage::Format_RGB888), qb(b->rgb.data(), 300, 200, 900, QImage::Format_RGB888);
  // The annotation sits in the margins and corners; the middle is the same picture.
  EXPECT_GT(differing_pixels(qa, qb), 200u);
  EXPECT_EQ(differing_pixels(qa.copy(110, 70, 80, 60), qb.copy(110, 70, 80, 60)), 0u);

  ExportRequest dicom = annotated;
  dicom.format = ExportRequest::Format::dicom;
  dicom.path = dir_ + "/export.dcm";
  run(dicom);
  ASSERT_TRUE(fs::exists(dicom.path));
  if (std::system("command -v dciodvfy >/dev/null 2>&1") != 0) GTEST_SKIP() << "dciodvfy not installed";
  const std::string report = dir_ + "/dciodvfy.txt";
  std::system(("dciodvfy -new " + dicom.path + " >" + report + " 2>&1").c_str());
  std::ifstream rep(report);
  std::string line, errors, all;
  while (std::getline(rep, line)) {
    all += line + "\n";
    if (line.rfind("Error", 0) == 0) errors += line + "\n";
  }
  // dciodvfy names the IOD it checked against: it read the file as a Secondary Capture image.
  EXPECT_NE(all.find("SCImage"), std::string::npos) << all;
  EXPECT_TRUE(errors.empty()) << errors;
}

TEST_F(Window, ABadFileShowsAnErrorAndKeepsTheScene) {
  const std::string bad = dir_ + "/broken.nii.gz";
  std::ofstream(bad) << "this is not a NIfTI file";
  const SceneDescription before = w_->model()->description();
  w_->open_path(QString::fromStdString(bad));
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  EXPECT_NE(w_->last_error().toStdString().find("broken.nii.gz"), std::string::npos) << w_->last_error().toStdString();
  auto* box = w_->findChild<QMessageBox*>("errorDialog");
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->isVisible());
  EXPECT_NE(box->text().toStdString().find("broken.nii.gz"), std::string::npos);
  EXPECT_TRUE(w_->model()->description() == before);
  EXPECT_EQ(differing_pixels(w_->view()->frame(), first_), 0u);
  // A bad mesh and a bad scene file: the same.
  std::ofstream(dir_ + "/bad.stl") << "solid x\nfacet normal 0 0 nan\n";
  w_->add_meshes({QString::fromStdString(dir_ + "/bad.stl")});
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  EXPECT_NE(w_->last_error().toStdString().find("bad.stl"), std::string::npos);
  std::ofstream(dir_ + "/bad.rvxscene") << R"({"format": "rendervox-scene", "version": 99})";
  w_->open_scene_file(QString::fromStdString(dir_ + "/bad.rvxscene"));
  EXPECT_NE(w_->last_error().toStdString().find("newer"), std::string::npos);
  EXPECT_TRUE(w_->model()->description() == before);
}

TEST_F(Window, DicomFolderOpensTheSeriesBrowser) {
  const std::string folder = dir_ + "/dicom";
  fs::create_directories(folder);
  for (int s = 0; s < 4; ++s) {
    test::SliceSpec spec;
    spec.instance_number = s + 1;
    spec.position = {0.0, 0.0, 2.0 * s};
    spec.pixels.resize(std::size_t(spec.rows * spec.columns));
    for (int j = 0; j < spec.rows; ++j)
      for (int i = 0; i < spec.columns; ++i) spec.pixels[std::size_t(j * spec.columns + i)] = test::test_pixel(i, j, s);
    test::write_dicom(folder + "/img" + std::to_string(s) + ".dcm", spec);
  }
  DicomBrowser browser(QString::fromStdString(folder), w_.get());
  ASSERT_TRUE(wait_for([&] { return browser.scan().has_value(); }));
  ASSERT_EQ(browser.table()->rowCount(), 1);
  EXPECT_EQ(browser.table()->item(0, 3)->text(), "CT");
  EXPECT_EQ(browser.table()->item(0, 4)->text(), QString("5 × 6 × 4"));
  EXPECT_EQ(browser.table()->item(0, 6)->text(), "4");
  browser.choose_row(0);
  ASSERT_NE(browser.chosen(), nullptr);
  w_->load_dicom_stack(*browser.chosen(), browser.folder());
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  ASSERT_TRUE(w_->last_error().isEmpty()) << w_->last_error().toStdString();
  EXPECT_EQ(w_->model()->volume_info().geometry.dims, glm::ivec3(5, 6, 4));
  EXPECT_EQ(w_->model()->description().series_uid, browser.chosen()->id);
  EXPECT_TRUE(w_->model()->description().objects.empty());  // the demo's instrument went with the demo
  settle(*w_);
}


TEST_F(Window, RtPlanAddsBeamsThatThePanelStylesAndTheSceneKeeps) {
  // A CT of 32 x 32 x 16 voxels of 6 mm about the origin (a water cylinder in air) and a plan of
  // two jaw beams on its frame of reference, isocentre at the origin.
  const std::string ct = dir_ + "/ct";
  fs::create_directories(ct);
  for (int k = 0; k < 16; ++k) {
    test::SliceSpec s;
    s.rows = s.columns = 32;
    s.row_spacing = s.column_spacing = 6.0;
    s.position = {-93.0, -93.0, -45.0 + 6.0 * k};
    s.instance_number = k + 1;
    s.patient_position = "HFS";
    s.pixels.assign(32 * 32, -1000);
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i)
        if ((i - 15.5) * (i - 15.5) + (j - 15.5) * (j - 15.5) < 144) s.pixels[std::size_t(j * 32 + i)] = 0;
    test::write_dicom(ct + "/ct" + std::to_string(k) + ".dcm", s);
  }
  test::PlanSpec plan;
  plan.beams = {test::jaw_plan_beam(1, "AP", 0, 0, 0, "0\\0\\0", "-30\\30\\-20\\20"),
                test::jaw_plan_beam(2, "LAT", 90, 0, 0, "0\\0\\0", "-25\\25\\-25\\25")};
  const std::string plan_path = dir_ + "/plan.dcm";
  test::write_rt_plan(plan_path, plan);

  SceneDescription d;
  d.volume_path = ct;
  d.camera = w_->model()->description().camera;
  w_->load_description(d, "ct");
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  ASSERT_TRUE(w_->last_error().isEmpty()) << w_->last_error().toStdString();
  const QImage ct_only = settle(*w_);

  w_->open_path(QString::fromStdString(plan_path));  // recognised as a plan by its modality
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  ASSERT_TRUE(w_->last_error().isEmpty()) << w_->last_error().toStdString();
  ASSERT_EQ(w_->model()->beams().size(), 2u);
  EXPECT_EQ(w_->model()->description().radiotherapy.rtplan_path, plan_path);
  QTableWidget* table = w_->beams_panel()->table();
  ASSERT_EQ(table->rowCount(), 2);
  EXPECT_TRUE(table->item(1, BeamsPanel::kName)->text().contains("LAT"));
  EXPECT_EQ(table->item(1, BeamsPanel::kGantry)->text(), QString("90.0°"));
  const QImage with_beams = settle(*w_);
  EXPECT_GT(differing_pixels(with_beams, ct_only), 100u);  // the beams' surfaces

  // The AP beam's surface off: the image changes, the choice is in the scene.
  table->item(0, BeamsPanel::kSurface)->setCheckState(Qt::Unchecked);
  EXPECT_FALSE(w_->model()->beams()[0].show_surface);
  EXPECT_TRUE(w_->model()->beams()[1].show_surface);
  const QImage surface_off = settle(*w_);
  EXPECT_GT(differing_pixels(surface_off, with_beams), 10u);

  // The LAT beam's highlight toggled: the anatomy it crosses is tinted (or no longer), the image
  // changes, the choice is in the scene.
  const bool highlighted = w_->model()->beams()[1].highlight;
  QTableWidgetItem* highlight = table->item(1, BeamsPanel::kHighlight);
  ASSERT_NE(highlight, nullptr);
  EXPECT_EQ(highlight->checkState() == Qt::Checked, highlighted);
  highlight->setCheckState(highlighted ? Qt::Unchecked : Qt::Checked);
  EXPECT_EQ(w_->model()->beams()[1].highlight, !highlighted);
  EXPECT_EQ(w_->model()->beams()[0].highlight, highlighted);
  const QImage styled = settle(*w_);
  EXPECT_GT(differing_pixels(styled, surface_off), 10u);

  // Saved and opened again (the plan read anew, the style applied): the same frame; rvx renders
  // the scene file to the same pixels.
  const std::string scene = dir_ + "/rt.rvxscene";
  ASSERT_TRUE(w_->save_scene(QString::fromStdString(scene)));
  const std::string png = dir_ + "/rvx.png";
  ASSERT_EQ(std::system((std::string(RVX_RVX_EXE) + " render --scene " + scene + " -o " + png + " >/dev/null").c_str()), 0);
  auto rvx_image = read_png(png);
  ASSERT_TRUE(rvx_image.ok()) << rvx_image.error();
  const QImage from_rvx(rvx_image->rgb.data(), rvx_image->width, rvx_image->height, rvx_image->width * 3,
                        QImage::Format_RGB888);
  EXPECT_EQ(differing_pixels(from_rvx, styled), 0u);
  w_->load_description(d, "ct");
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  EXPECT_TRUE(w_->model()->beams().empty());
  w_->open_scene_file(QString::fromStdString(scene));
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  ASSERT_TRUE(w_->last_error().isEmpty()) << w_->last_error().toStdString();
  ASSERT_EQ(w_->model()->beams().size(), 2u);
  EXPECT_FALSE(w_->model()->beams()[0].show_surface);
  EXPECT_EQ(w_->model()->beams()[1].highlight, !highlighted);
  EXPECT_EQ(differing_pixels(settle(*w_), styled), 0u);

  // A plan of another image set is refused by name; the scene stays.
  test::PlanSpec other = plan;
  other.frame_of_reference_uid = "1.2.3";
  const std::string other_path = dir_ + "/other.dcm";
  test::write_rt_plan(other_path, other);
  const SceneDescription before = w_->model()->description();
  w_->open_rt_plan(QString::fromStdString(other_path));
  ASSERT_TRUE(wait_for([&] { return !w_->loading(); }));
  EXPECT_TRUE(w_->last_error().contains("other.dcm")) << w_->last_error().toStdString();
  EXPECT_TRUE(w_->model()->description() == before);
  EXPECT_EQ(w_->model()->beams().size(), 2u);
}

}  // namespace
}  // namespace rvx::gui

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
