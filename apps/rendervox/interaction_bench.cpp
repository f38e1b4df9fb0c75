// rendervox_interaction_bench: how immediate the application feels on the seed paper's scene
// (Colin27 brain + the 9,184-face head surface) in a 512x512 view. It drags the view with
// synthetic mouse events, as a user would, and reports
//   - the time from each mouse move to the first (reduced) frame painted for it,
//   - the full 512x512 refinement after the button is released (to the last tile painted),
//   - stalls of the UI thread while rendering (a 2 ms timer; any gap over 16 ms counts).
// Targets (issue 11): first frame <= 33 ms, no UI stall over 16 ms. Not a test: it reports.
//
//   rendervox_interaction_bench [--moves N] [--interval-ms MS] [--size N] [--json FILE]
#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "bench/paper_scene.h"
#include "cli/parse.h"
#include "gui/main_window.h"
#include "gui/volume_info.h"

namespace {

using rvx::gui::FrameInfo;
using rvx::gui::SteadyClock;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = p * double(v.size() - 1);
  const std::size_t i = std::size_t(at);
  const double f = at - double(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

void mouse(QWidget* w, QEvent::Type type, QPointF at, Qt::MouseButtons buttons) {
  QMouseEvent e(type, at, w->mapToGlobal(at), type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton, buttons,
                Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

}  // namespace

int main(int argc, char** argv) {
  if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  int moves = 90, interval_ms = 16, size = 512;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : std::string(); };
    if (a == "--moves") moves = rvx::parse_int(next()).value_or(-1);
    else if (a == "--interval-ms") interval_ms = rvx::parse_int(next()).value_or(-1);
    else if (a == "--size") size = rvx::parse_int(next()).value_or(-1);
    else if (a == "--json") json_path = next();
    else {
      std::fprintf(stderr, "usage: rendervox_interaction_bench [--moves N] [--interval-ms MS] [--size N] [--json FILE]\n");
      return 2;
    }
  }
  if (moves <= 0 || interval_ms <= 0 || size < 64) {
    std::fprintf(stderr, "rendervox_interaction_bench: bad option value\n");
    return 2;
  }

  std::printf("loading the paper scene (Colin27 + 9,184-face head) ...\n");
  auto scene = rvx::load_paper_scene();
  if (!scene) {
    std::fprintf(stderr, "rendervox_interaction_bench: %s\n", scene.error().c_str());
    return 1;
  }
  rvx::SceneDescription d;
  d.classification.table = scene->transfer_function;
  d.classification.source = "paper";
  std::vector<rvx::TriangleMesh> geometry;
  for (auto& m : scene->meshes) {
    rvx::SceneObject o;
    o.path = m.name.empty() ? "head" : m.name;
    o.name = "head surface";
    o.color = glm::vec3(m.rgba);
    o.opacity = m.rgba.a;
    o.placement.base = m.transform;
    m.transform = glm::dmat4(1.0);
    d.objects.push_back(o);
    geometry.push_back(std::move(m));
  }
  d.background = scene->background;
  const rvx::gui::VolumeInfo info = rvx::gui::measure_volume(*scene->volume, false, true);

  rvx::gui::MainWindow window;
  rvx::gui::RenderView* view = window.view();
  view->setFixedSize(size, size);
  window.show();
  window.model()->replace_scene(std::move(scene->volume), std::nullopt, std::move(geometry), d, info);
  window.model()->set_viewport(size, size);

  std::vector<double> first_frame_ms, preview_render_ms, stalls;
  double refine_ms = 0.0, full_render_ms = 0.0, max_gap_ms = 0.0;
  int preview_factor = 0;
  std::uint64_t full_rays = 0;
  enum class Phase { warmup, drag, refine, done } phase = Phase::warmup;
  std::uint64_t last_seen_request = 0;
  SteadyClock::time_point release_time{};

  // UI-thread responsiveness: a 2 ms timer; a late firing is a stall of the event loop.
  QElapsedTimer probe_clock;
  qint64 last_tick = -1;
  QTimer probe;
  probe.setTimerType(Qt::PreciseTimer);
  probe.setInterval(2);
  QObject::connect(&probe, &QTimer::timeout, [&] {
    const qint64 now = probe_clock.nsecsElapsed();
    if (last_tick >= 0 && (phase == Phase::drag || phase == Phase::refine)) {
      const double gap = double(now - last_tick) / 1e6;
      max_gap_ms = std::max(max_gap_ms, gap);
      if (gap > 16.0) stalls.push_back(gap);
    }
    last_tick = now;
  });

  int sent = 0;
  QTimer mover;
  mover.setTimerType(Qt::PreciseTimer);
  mover.setInterval(interval_ms);
  const QPointF centre(size / 2.0, size / 2.0);
  QObject::connect(&mover, &QTimer::timeout, [&] {
    if (sent == moves) {
      mover.stop();
      mouse(view, QEvent::MouseButtonRelease, centre + QPointF(3.0 * sent, 0.0), Qt::NoButton);
      release_time = SteadyClock::now();
      phase = Phase::refine;
      return;
    }
    ++sent;
    // Back and forth across 60 degrees: a radiologist turning the head to look around.
    const double x = 3.0 * ((sent / 50) % 2 ? 50 - sent % 50 : sent % 50);
    mouse(view, QEvent::MouseMove, centre + QPointF(x, 0.0), Qt::LeftButton);
  });

  QObject::connect(view, &rvx::gui::RenderView::framePainted, [&](const FrameInfo& f, double latency_ms) {
    if (phase == Phase::warmup && f.kind == FrameInfo::Kind::full) {
      phase = Phase::drag;
      probe_clock.start();
      probe.start();
      mouse(view, QEvent::MouseButtonPress, centre, Qt::LeftButton);
      mover.start();
      return;
    }
    if (phase == Phase::drag && f.kind == FrameInfo::Kind::preview && f.request != last_seen_request) {
      last_seen_request = f.request;
      first_frame_ms.push_back(latency_ms);
      preview_render_ms.push_back(f.render_ms);
      preview_factor = f.preview_factor;
    }
    if (phase == Phase::refine && f.kind == FrameInfo::Kind::full) {
      refine_ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - release_time).count();
      full_render_ms = f.render_ms;
      full_rays = f.rays;
      phase = Phase::done;
      probe.stop();
      QTimer::singleShot(0, &app, &QApplication::quit);
    }
  });
  QTimer::singleShot(120000, &app, [&] {
    std::fprintf(stderr, "rendervox_interaction_bench: timed out\n");
    app.exit(1);
  });
  if (app.exec() != 0) return 1;

  const double median = percentile(first_frame_ms, 0.5), p90 = percentile(first_frame_ms, 0.9);
  const double worst = first_frame_ms.empty() ? 0.0 : *std::max_element(first_frame_ms.begin(), first_frame_ms.end());
  std::printf("\nInteraction on the paper scene, %dx%d view, %d mouse moves every %d ms\n", size, size, moves, interval_ms);
  std::printf("  mouse move -> first frame painted: median %.1f ms, 90%% %.1f ms, max %.1f ms (%zu frames)  [target <= 33 ms: %s]\n",
              median, p90, worst, first_frame_ms.size(), p90 <= 33.0 ? "met" : "missed");
  std::printf("  reduced frame: every %d-th ray, render median %.1f ms\n", preview_factor, percentile(preview_render_ms, 0.5));
  std::printf("  full %dx%d refinement after release: %.1f ms to the last tile painted (render %.1f ms, %llu rays)\n",
              size, size, refine_ms, full_render_ms, static_cast<unsigned long long>(full_rays));
  std::printf("  UI thread: longest gap of a 2 ms timer %.1f ms; gaps over 16 ms: %zu  [target: none: %s]\n", max_gap_ms,
              stalls.size(), stalls.empty() ? "met" : "missed");
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\"size\": " << size << ", \"moves\": " << moves << ", \"interval_ms\": " << interval_ms
        << ", \"first_frame_ms\": {\"median\": " << median << ", \"p90\": " << p90 << ", \"max\": " << worst
        << ", \"count\": " << first_frame_ms.size() << "}, \"preview_factor\": " << preview_factor
        << ", \"preview_render_ms_median\": " << percentile(preview_render_ms, 0.5) << ", \"refine_ms\": " << refine_ms
        << ", \"full_render_ms\": " << full_render_ms << ", \"ui_max_gap_ms\": " << max_gap_ms
        << ", \"ui_stalls_over_16ms\": " << stalls.size() << "}\n";
  }
  return 0;
}
