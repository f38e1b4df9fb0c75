// rendervox_interaction_bench: how immediate the application feels on the seed paper's scene
// (Colin27 brain + the 9,184-face head surface) in a 512x512 view. It drags the view with
// synthetic mouse events at a mouse's pace, several drags in a row, and reports medians of
//   - every mouse move's time to the first frame painted that shows it (the frame of its own
//     request or of a later one: a move whose request was superseded waits for the next frame,
//     and that wait is counted too),
//   - the full 512x512 refinement after each release (to the first and to the last tile painted),
//   - stalls of the UI thread while dragging and refining (a 2 ms timer; any gap over 16 ms
//     counts).
// Targets (issue 11): first frame <= 33 ms, no UI stall over 16 ms. A bench, not a test: it
// reports, it asserts nothing. The first drag is a warm-up and is not counted.
//
//   rendervox_interaction_bench [--drags N] [--moves N] [--interval-ms MS] [--size N]
//                               [--threads N] [--json FILE]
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
#include "bench/machine_load.h"
#include "cli/parse.h"
#include "gui/main_window.h"
#include "gui/volume_info.h"

namespace {

using rvx::load_average;
using rvx::thread_cpu_ms;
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

double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

double ms_between(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

void mouse(QWidget* w, QEvent::Type type, QPointF at, Qt::MouseButtons buttons) {
  QMouseEvent e(type, at, w->mapToGlobal(at), type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton, buttons,
                Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

// Times every event the UI thread handles (outermost delivery only): wall time, which includes
// waiting for a core on a loaded machine, and the thread's own CPU time, which is what the
// application's UI code costs.
class TimedApplication : public QApplication {
 public:
  using QApplication::QApplication;
  bool measuring = false;
  std::vector<double> wall_ms, cpu_ms;
  bool notify(QObject* receiver, QEvent* event) override {
    if (!measuring || depth_ > 0) {
      ++depth_;
      const bool r = QApplication::notify(receiver, event);
      --depth_;
      return r;
    }
    ++depth_;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    const bool r = QApplication::notify(receiver, event);
    cpu_ms.push_back(thread_cpu_ms() - c0);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    --depth_;
    return r;
  }

 private:
  int depth_ = 0;
};

struct Summary {
  double median = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0;
  std::size_t count = 0;
};

Summary summarise(const std::vector<double>& v) {
  return {percentile(v, 0.5), percentile(v, 0.9), percentile(v, 0.99), max_of(v), v.size()};
}

std::string json(const Summary& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "{\"median\": %.2f, \"p90\": %.2f, \"p99\": %.2f, \"max\": %.2f, \"count\": %zu}", s.median,
                s.p90, s.p99, s.max, s.count);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  TimedApplication app(argc, argv);
  int drags = 10, moves = 90, interval_ms = 16, size = 512, threads = 0;
  std::string json_path;
  const char* usage =
      "usage: rendervox_interaction_bench [--drags N] [--moves N] [--interval-ms MS] [--size N] [--threads N] "
      "[--json FILE]\n";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : std::string(); };
    if (a == "--drags") drags = rvx::parse_int(next()).value_or(-1);
    else if (a == "--moves") moves = rvx::parse_int(next()).value_or(-1);
    else if (a == "--interval-ms") interval_ms = rvx::parse_int(next()).value_or(-1);
    else if (a == "--size") size = rvx::parse_int(next()).value_or(-1);
    else if (a == "--threads") threads = rvx::parse_int(next()).value_or(-1);
    else if (a == "--json") json_path = next();
    else if (a == "--help" || a == "-h") {
      std::printf("%s", usage);
      return 0;
    } else {
      std::fprintf(stderr, "rendervox_interaction_bench: unknown option %s\n%s", a.c_str(), usage);
      return 2;
    }
  }
  if (drags <= 0 || moves <= 0 || interval_ms <= 0 || size < 64 || threads < 0) {
    std::fprintf(stderr, "rendervox_interaction_bench: bad option value\n%s", usage);
    return 2;
  }
  const std::string load_before = load_average();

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
  std::size_t faces = 0;
  for (auto& m : scene->meshes) {
    rvx::SceneObject o;
    o.path = m.name.empty() ? "head" : m.name;
    o.name = "head surface";
    o.color = glm::vec3(m.rgba);
    o.opacity = m.rgba.a;
    o.placement.base = m.transform;
    m.transform = glm::dmat4(1.0);
    faces += m.triangles.size();
    d.objects.push_back(o);
    geometry.push_back(std::move(m));
  }
  d.background = scene->background;
  const rvx::gui::VolumeInfo info = rvx::gui::measure_volume(*scene->volume, false, true);

  rvx::gui::MainWindow window;
  rvx::gui::RenderView* view = window.view();
  rvx::gui::RenderController* controller = window.controller();
  controller->set_threads(threads);
  view->setFixedSize(size, size);
  window.show();
  window.model()->replace_scene(std::move(scene->volume), std::nullopt, std::move(geometry), d, info);
  window.model()->set_viewport(size, size);

  // Samples of the measured drags (the warm-up drag, number 0, is not counted).
  std::vector<double> move_to_frame_ms, own_request_ms, preview_render_ms, refine_first_ms, refine_full_ms,
      full_render_ms, drag_gaps_ms, refine_gaps_ms, queue_ms, worker_ms, deliver_ms;
  std::vector<int> factors;
  std::size_t superseded_by_release = 0, full_rays = 0;

  struct PendingMove {
    std::uint64_t request;
    SteadyClock::time_point sent;
  };
  std::vector<PendingMove> pending;
  enum class Phase { warmup, drag, refine, pause, done } phase = Phase::warmup;
  int drag_index = 0, sent = 0;
  std::uint64_t release_request = 0;
  bool refine_first_seen = false;
  SteadyClock::time_point release_time{};
  const QPointF centre(size / 2.0, size / 2.0);
  auto counted = [&] { return drag_index > 0; };

  // UI-thread responsiveness: a 2 ms timer; a late firing is a stall of the event loop.
  QElapsedTimer probe_clock;
  probe_clock.start();
  qint64 last_tick = -1;
  QTimer probe;
  probe.setTimerType(Qt::PreciseTimer);
  probe.setInterval(2);
  QObject::connect(&probe, &QTimer::timeout, [&] {
    const qint64 now = probe_clock.nsecsElapsed();
    if (last_tick >= 0 && counted()) {
      const double gap = double(now - last_tick) / 1e6;
      if (phase == Phase::drag) drag_gaps_ms.push_back(gap);
      else if (phase == Phase::refine) refine_gaps_ms.push_back(gap);
    }
    last_tick = now;
  });
  probe.start();

  QTimer mover;
  mover.setTimerType(Qt::PreciseTimer);
  mover.setInterval(interval_ms);
  auto start_drag = [&] {
    phase = Phase::drag;
    app.measuring = counted();
    sent = 0;
    pending.clear();
    mouse(view, QEvent::MouseButtonPress, centre, Qt::LeftButton);
    mover.start();
  };
  QObject::connect(&mover, &QTimer::timeout, [&] {
    if (sent == moves) {
      mover.stop();
      if (counted()) superseded_by_release += pending.size();
      pending.clear();
      release_time = SteadyClock::now();
      phase = Phase::refine;
      refine_first_seen = false;
      mouse(view, QEvent::MouseButtonRelease, centre + QPointF(3.0, 0.0), Qt::NoButton);
      release_request = controller->last_request();
      return;
    }
    ++sent;
    // Back and forth across 60 degrees: a radiologist turning the head to look around.
    const double x = 3.0 * ((sent / 50) % 2 ? 50 - sent % 50 : sent % 50);
    const auto t = SteadyClock::now();
    const std::uint64_t before = controller->last_request();
    mouse(view, QEvent::MouseMove, centre + QPointF(x, 0.0), Qt::LeftButton);
    const std::uint64_t id = controller->last_request();
    if (id != before) pending.push_back({id, t});
  });

  QObject::connect(view, &rvx::gui::RenderView::framePainted, [&](const FrameInfo& f, double) {
    const auto now = SteadyClock::now();
    if (phase == Phase::warmup && f.kind == FrameInfo::Kind::full) {
      start_drag();
      return;
    }
    if (phase == Phase::drag) {
      // Every move this frame shows (its own request or an older one) has waited until now.
      auto it = std::partition(pending.begin(), pending.end(), [&](const PendingMove& m) { return m.request > f.request; });
      if (counted()) {
        for (auto m = it; m != pending.end(); ++m) {
          move_to_frame_ms.push_back(ms_between(m->sent, now));
          if (m->request == f.request) {
            own_request_ms.push_back(ms_between(m->sent, now));
            // Where the time went: waiting for the worker (the frame in flight), the worker's
            // whole job (render_ms and what surrounds it), the hand-over and the paint.
            queue_ms.push_back(ms_between(m->sent, f.started));
            worker_ms.push_back(ms_between(f.started, f.posted));
            deliver_ms.push_back(ms_between(f.posted, now));
          }
        }
        if (f.kind == FrameInfo::Kind::preview) {
          preview_render_ms.push_back(f.render_ms);
          factors.push_back(f.preview_factor);
        }
      }
      pending.erase(it, pending.end());
      return;
    }
    if (phase == Phase::refine && f.request >= release_request) {
      if (!refine_first_seen) {
        refine_first_seen = true;
        if (counted()) refine_first_ms.push_back(ms_between(release_time, now));
      }
      if (f.kind == FrameInfo::Kind::full) {
        if (counted()) {
          refine_full_ms.push_back(ms_between(release_time, now));
          full_render_ms.push_back(f.render_ms);
          full_rays = f.rays;
        }
        if (++drag_index > drags) {
          phase = Phase::done;
          app.measuring = false;
          QTimer::singleShot(0, &app, &QApplication::quit);
        } else {
          phase = Phase::pause;  // the user looks at the picture before the next drag
          app.measuring = false;
          QTimer::singleShot(300, &app, start_drag);
        }
      }
    }
  });
  QTimer::singleShot(60000 + drags * (moves * interval_ms + 5000), &app, [&] {
    std::fprintf(stderr, "rendervox_interaction_bench: timed out\n");
    app.exit(1);
  });
  if (app.exec() != 0) return 1;
  const std::string load_after = load_average();

  const Summary first = summarise(move_to_frame_ms), own = summarise(own_request_ms),
                preview = summarise(preview_render_ms), rfirst = summarise(refine_first_ms),
                rfull = summarise(refine_full_ms), frender = summarise(full_render_ms), dgap = summarise(drag_gaps_ms),
                rgap = summarise(refine_gaps_ms), ewall = summarise(app.wall_ms), ecpu = summarise(app.cpu_ms);
  auto over = [](const std::vector<double>& v, double ms) {
    return std::size_t(std::count_if(v.begin(), v.end(), [&](double g) { return g > ms; }));
  };
  const std::size_t stalls = over(drag_gaps_ms, 16.0) + over(refine_gaps_ms, 16.0);
  std::vector<int> sorted_factors = factors;
  std::sort(sorted_factors.begin(), sorted_factors.end());
  const int factor = sorted_factors.empty() ? 0 : sorted_factors[sorted_factors.size() / 2];

  std::printf("\nInteraction on the paper scene (%zu faces), %dx%d view, %d drags of %d mouse moves every %d ms, "
              "caster threads %s\n",
              faces, size, size, drags, moves, interval_ms, threads ? std::to_string(threads).c_str() : "all");
  std::printf("load average before %s, after %s\n", load_before.c_str(), load_after.c_str());
  std::printf("  mouse move -> first frame painted showing it: median %.1f ms, 90%% %.1f, 99%% %.1f, max %.1f "
              "(%zu moves)  [target <= 33 ms: median %s, 90%% %s]\n",
              first.median, first.p90, first.p99, first.max, first.count, first.median <= 33.0 ? "met" : "missed",
              first.p90 <= 33.0 ? "met" : "missed");
  std::printf("    of these, the moves whose own request was rendered: median %.1f ms, 90%% %.1f (%zu moves); %zu "
              "moves still waiting at a release (not counted)\n",
              own.median, own.p90, own.count, superseded_by_release);
  std::printf("      where it went (medians): waiting for the worker %.1f ms, the worker's job %.1f ms, hand-over and "
              "paint %.1f ms\n",
              percentile(queue_ms, 0.5), percentile(worker_ms, 0.5), percentile(deliver_ms, 0.5));
  std::printf("  reduced frame: every %d-th ray (median factor), render median %.1f ms, 90%% %.1f (%zu frames)\n", factor,
              preview.median, preview.p90, preview.count);
  std::printf("  full %dx%d refinement after release: first tiles painted median %.1f ms, last tile median %.1f ms "
              "(90%% %.1f, %zu releases); its render median %.1f ms, %zu rays\n",
              size, size, rfirst.median, rfull.median, rfull.p90, rfull.count, frender.median, full_rays);
  std::printf("  UI thread (2 ms timer): longest gap while dragging %.1f ms (99%% %.1f), while refining %.1f ms (99%% "
              "%.1f); gaps over 16 ms: %zu  [target none: %s]\n",
              dgap.max, dgap.p99, rgap.max, rgap.p99, stalls, stalls == 0 ? "met" : "missed");
  std::printf("  UI thread's events (%zu handled while dragging and refining): longest %.1f ms wall (99%% %.2f), "
              "longest %.1f ms of its own CPU time (99%% %.2f); over 16 ms: %zu wall, %zu CPU\n",
              ewall.count, ewall.max, ewall.p99, ecpu.max, ecpu.p99, over(app.wall_ms, 16.0), over(app.cpu_ms, 16.0));
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\"size\": " << size << ", \"faces\": " << faces << ", \"drags\": " << drags << ", \"moves_per_drag\": " << moves
        << ", \"interval_ms\": " << interval_ms << ", \"threads\": " << threads << ", \"load_before\": \"" << load_before
        << "\", \"load_after\": \"" << load_after << "\", \"move_to_frame_ms\": " << json(first)
        << ", \"own_request_ms\": " << json(own) << ", \"own_request_queue_ms\": " << json(summarise(queue_ms))
        << ", \"own_request_worker_ms\": " << json(summarise(worker_ms))
        << ", \"own_request_paint_ms\": " << json(summarise(deliver_ms)) << ", \"moves_waiting_at_release\": " << superseded_by_release
        << ", \"preview_factor_median\": " << factor << ", \"preview_render_ms\": " << json(preview)
        << ", \"refine_first_ms\": " << json(rfirst) << ", \"refine_full_ms\": " << json(rfull)
        << ", \"full_render_ms\": " << json(frender) << ", \"full_rays\": " << full_rays
        << ", \"ui_gap_drag_ms\": " << json(dgap) << ", \"ui_gap_refine_ms\": " << json(rgap)
        << ", \"ui_stalls_over_16ms\": " << stalls << ", \"ui_event_wall_ms\": " << json(ewall)
        << ", \"ui_event_cpu_ms\": " << json(ecpu) << ", \"ui_events_over_16ms_wall\": " << over(app.wall_ms, 16.0)
        << ", \"ui_events_over_16ms_cpu\": " << over(app.cpu_ms, 16.0) << "}\n";
  }
  return 0;
}
