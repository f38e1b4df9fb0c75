#include "gui/application.h"

#include <QApplication>
#include <QIcon>
#include <QMessageBox>
#include <QTimer>

#include <algorithm>

#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/options.h"
#include "cli/scene_job.h"
#include "gui/main_window.h"
#include "io/atomic_file.h"
#include "io/file_types.h"
#include "io/png.h"
#include "io/scene_file.h"
#include "io/scene_loader.h"

namespace rvx::gui {
namespace {

// A bare path becomes the option it stands for: a scene file, a mesh, or the volume.
std::vector<std::string> with_path_options(std::vector<std::string> args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (!a.empty() && a[0] == '-') {
      if (const OptionSpec* spec = find_option(a); spec && spec->value) ++i;
      continue;
    }
    const std::string ext = file_extension(a);
    const char* option = ext == kSceneFileExtension || ext == "json" ? "--scene"
                         : is_mesh_extension(ext)                    ? "--mesh"
                                                                     : "--volume";
    args.insert(args.begin() + std::ptrdiff_t(i), option);
    ++i;
  }
  return args;
}

}  // namespace

int run_application(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName("RenderVox");
  QApplication::setOrganizationName("RenderVox");
  // The installed rendervox.desktop and its hicolor icon: the shell names and shows the windows by
  // them (the SVG icon needs Qt's SVG plugin, which the package recommends; without it, no icon).
  QGuiApplication::setDesktopFileName("rendervox");
  QApplication::setWindowIcon(QIcon::fromTheme("rendervox"));
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rendervox [PATH] [--scene FILE.rvxscene] [options] [--screenshot OUT.png]\n"
                   "                 [--window-shot OUT.png] [--save-scene FILE.rvxscene]\n"
                   "PATH: a DICOM folder or file, NIfTI, MetaImage, a scene file or a mesh. Without one, the\n"
                   "embedded demo scene. -o OUT.png is --screenshot.\n\n"
                << render_options_usage(OptionScope::application);
      return 0;
    }
  args = with_path_options(std::move(args));
  auto scene_job = scene_job_from_args(args, OptionScope::application, read_scene_file, describe_request);
  // Batch runs report on stderr only; an interactive start shows the problem in a dialog too.
  bool batch = true;
  for (const char* flag : {"--screenshot", "--window-shot", "-o", "--save-scene"})
    batch = batch && std::find(args.begin(), args.end(), flag) == args.end();
  batch = !batch;
  auto fail = [&](const std::string& message) {
    std::fprintf(stderr, "rendervox: %s\n", message.c_str());
    if (!batch) QMessageBox::critical(nullptr, "RenderVox", QString::fromStdString(message));
    return 1;
  };
  if (!scene_job) return fail(scene_job.error());
  RenderJob* job = &scene_job->job;
  SceneDescription& description = scene_job->description;
  if (job->screenshot_path.empty()) job->screenshot_path = job->output_path;  // -o: the frame
  for (const auto& [path, flag] : {std::pair{job->screenshot_path, "--screenshot"}, std::pair{job->window_shot_path, "--window-shot"}})
    if (!path.empty())
      if (auto why = check_output_path(path, "png"); !why.empty()) return fail(std::string(flag) + ": " + why);

  if (!job->save_scene_path.empty()) {
    if (auto why = check_output_path(job->save_scene_path, kSceneFileExtension); !why.empty())
      return fail("--save-scene: " + why);
    SceneDescription resolved = description;
    auto loaded = load_scene(resolved);
    if (!loaded) return fail(job->scene_file.empty() ? flag_message(loaded.error_value()) : loaded.error());
    if (auto st = write_scene_file(job->save_scene_path, resolved); !st) return fail(st.error());
    std::printf("wrote %s\n", job->save_scene_path.c_str());
    if (job->screenshot_path.empty() && job->window_shot_path.empty()) return 0;
  }

  MainWindow window;
  const Camera wanted = description.camera;
  const std::string screenshot = job->screenshot_path, window_shot = job->window_shot_path;
  int status = 0;
  auto finish = [&](int code) {
    status = code;
    QTimer::singleShot(0, &app, [&app, code] { app.exit(code); });
  };
  QObject::connect(&window, &MainWindow::loaded, &window, [&] {
    if (batch && !window.last_error().isEmpty()) {
      std::fprintf(stderr, "rendervox: %s\n", window.last_error().toStdString().c_str());
      finish(1);
    }
  });
  std::function<void()> then;
  if (!screenshot.empty()) {
    // The view's full frame at the scene's viewport size: what rvx render --scene gives.
    then = [&] {
      Camera c = window.model()->description().camera;
      c.width = wanted.width;
      c.height = wanted.height;
      const quint64 id = window.controller()->request_offscreen(c);
      QObject::connect(window.controller(), &RenderController::offscreenDone, &window,
                       [&, id](quint64 done, std::shared_ptr<const Image> image, const FrameInfo&) {
                         if (done != id) return;
                         if (auto st = write_png(screenshot, {image->width, image->height, image->to_rgb8()}); !st) {
                           std::fprintf(stderr, "rendervox: %s\n", st.error().c_str());
                           return finish(1);
                         }
                         std::printf("wrote %s (%dx%d)\n", screenshot.c_str(), image->width, image->height);
                         if (window_shot.empty()) finish(0);
                       });
      QObject::connect(window.controller(), &RenderController::offscreenFailed, &window,
                       [&, id](quint64 done, const QString& message) {
                         if (done != id) return;
                         std::fprintf(stderr, "rendervox: %s\n", message.toStdString().c_str());
                         finish(1);
                       });
    };
  }
  if (!window_shot.empty()) {
    auto previous = then;
    then = [&, previous] {
      if (previous) previous();
      // The first full frame after the load, painted: then the window as it is.
      QObject::connect(window.view(), &RenderView::framePainted, &window, [&](const FrameInfo& info, double) {
        // The full frame of the latest request: the window as it settles.
        if (info.kind != FrameInfo::Kind::full || info.request != window.controller()->last_request() || status != 0)
          return;
        QTimer::singleShot(50, &window, [&] {
          if (!window.grab().save(QString::fromStdString(window_shot), "PNG")) {
            std::fprintf(stderr, "rendervox: %s: cannot write\n", window_shot.c_str());
            return finish(1);
          }
          std::printf("wrote %s\n", window_shot.c_str());
          finish(0);
        });
      });
    };
  }
  if (screenshot.empty() || !window_shot.empty()) window.show();
  window.load_description(description, QString::fromStdString(job->scene_file.empty() ? "the scene" : job->scene_file),
                          then, /*fit_viewport=*/!job->scene_file.empty());
  const int code = app.exec();
  return status ? status : code;
}

}  // namespace rvx::gui
