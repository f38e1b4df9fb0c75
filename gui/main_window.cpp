#include "gui/main_window.h"

#include <QApplication>
#include <QImage>
#include <QKeyEvent>
#include <QMessageBox>
#include <QPixmap>
#include <QStatusBar>

#include <algorithm>
#include <cstdio>

#include "io/scene_loader.h"
#include "render/caster.h"

namespace rvx::gui {

MainWindow::MainWindow(Scene scene, RenderJob job, std::string grab_path)
    : scene_(std::move(scene)), job_(std::move(job)), grab_path_(std::move(grab_path)) {
  setWindowTitle("RenderVox");
  prepared_faces_ = prepare_faces(scene_.meshes);
  view_ = new QLabel(this);
  view_->setAlignment(Qt::AlignCenter);
  view_->setMinimumSize(64, 64);
  view_->setStyleSheet("background: black;");
  setCentralWidget(view_);
  statusBar()->showMessage("Arrow keys turn the view, +/- zoom");
  resize(job_.camera.width, job_.camera.height + 24);
}

MainWindow::~MainWindow() { stop_render(); }

void MainWindow::stop_render() {
  cancel_ = true;
  if (worker_.joinable()) worker_.join();
  cancel_ = false;
}

void MainWindow::show_image(const Image& image) {
  const auto rgb = image.to_rgb8();
  QImage q(rgb.data(), image.width, image.height, image.width * 3, QImage::Format_RGB888);
  view_->setPixmap(QPixmap::fromImage(q.copy()));
}

void MainWindow::start_render() {
  stop_render();
  job_.camera.width = std::max(16, view_->width());
  job_.camera.height = std::max(16, view_->height());
  worker_ = std::thread([this, camera = job_.camera, settings = job_.settings]() mutable {
    settings.cancel = &cancel_;
    settings.cache = &frame_cache_;
    settings.prepared_faces = &prepared_faces_;
    auto image = std::make_shared<Image>();
    auto stats = rvx::render(scene_, camera, settings, *image);
    if (!stats) return;  // cancelled by a newer frame, or an error already shown at load
    const QString msg = QString("%1x%2  %3 ms  %4 rays").arg(image->width).arg(image->height)
                            .arg(stats->render_ms, 0, 'f', 1).arg(qulonglong(stats->rays));
    QMetaObject::invokeMethod(this, [this, image, msg] {
      show_image(*image);
      statusBar()->showMessage(msg);
      if (!grab_path_.empty()) {
        const bool saved = grab().save(QString::fromStdString(grab_path_), "PNG");
        if (!saved) std::fprintf(stderr, "rendervox: %s: cannot write\n", grab_path_.c_str());
        QApplication::exit(saved ? 0 : 1);
      }
    }, Qt::QueuedConnection);
  });
}

void MainWindow::resizeEvent(QResizeEvent* event) {
  QMainWindow::resizeEvent(event);
  start_render();
}

void MainWindow::keyPressEvent(QKeyEvent* event) {
  auto& cam = job_.camera;
  switch (event->key()) {
    case Qt::Key_Left: cam.azimuth_deg -= 10; break;
    case Qt::Key_Right: cam.azimuth_deg += 10; break;
    case Qt::Key_Up: cam.elevation_deg = std::min(90.0, cam.elevation_deg + 10); break;
    case Qt::Key_Down: cam.elevation_deg = std::max(-90.0, cam.elevation_deg - 10); break;
    case Qt::Key_Plus: case Qt::Key_Equal: cam.zoom *= 1.2; break;
    case Qt::Key_Minus: cam.zoom /= 1.2; break;
    default: QMainWindow::keyPressEvent(event); return;
  }
  start_render();
}

int run_application(int argc, char** argv) {
  QApplication app(argc, argv);
  std::vector<std::string> args(argv + 1, argv + argc);
  // `rendervox PATH` (as the desktop file opens a file): the path is the volume.
  if (!args.empty() && !args[0].empty() && args[0][0] != '-') args.insert(args.begin(), "--volume");
  const bool grab = std::find(args.begin(), args.end(), "-o") != args.end();
  auto report = [&](const std::string& message) {
    std::fprintf(stderr, "rendervox: %s\n", message.c_str());
    if (!grab) QMessageBox::critical(nullptr, "RenderVox", QString::fromStdString(message));
    return 1;
  };
  auto job = parse_render_args(args);
  if (!job) return report(job.error());
  auto scene = load_scene(job->scene);
  if (!scene) return report(flag_message(scene.error_value()));
  const std::string grab_path = grab ? job->output_path : std::string();
  MainWindow window(std::move(scene.value()), std::move(job.value()), grab_path);
  window.show();
  return app.exec();
}

}  // namespace rvx::gui
