#include "gui/render_controller.h"

#include <QMetaObject>

#include <algorithm>

#include "cli/scene_job.h"
#include "render/tiles.h"

namespace rvx::gui {
namespace {

// The reduced frame aims at this time, leaving room in 1/30 s for showing it.
constexpr double kPreviewTargetMs = 20.0;
constexpr int kMinPreviewFactor = 3, kMaxPreviewFactor = 12;
constexpr auto kPartialInterval = std::chrono::milliseconds(33);

QImage to_qimage(const Image& image) {
  QImage q(image.width, image.height, QImage::Format_RGB888);
  const auto rgb = image.to_rgb8();
  for (int y = 0; y < image.height; ++y)
    std::copy_n(rgb.data() + std::size_t(y) * std::size_t(image.width) * 3, std::size_t(image.width) * 3,
                q.scanLine(y));
  return q;
}

void fill_info(FrameInfo& info, const RenderStats& stats) {
  info.width = int(stats.width);
  info.height = int(stats.height);
  info.render_ms = stats.render_ms;
  info.rays = stats.rays;
  info.ray_face_tests = stats.ray_face_tests;
  info.intercepted_faces = stats.intercepted_faces;
  info.faces = stats.faces;
}

}  // namespace

RenderController::RenderController(SceneModel* model, QObject* parent) : QObject(parent), model_(model) {
  worker_ = std::thread([this] { run(); });
}

RenderController::~RenderController() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  cancel_view_ = true;
  cancel_offscreen_ = true;
  wake_.notify_all();
  worker_.join();
}

RenderController::Job RenderController::snapshot() const {
  Job job;
  job.description = model_->description();
  job.geometry = model_->geometry();
  job.beams = model_->beams();
  job.rt_geometry = model_->rt_geometry();
  job.camera = job.description.camera;
  return job;
}

void RenderController::post(Job job) {
  auto voxels = model_->take_pending_voxels();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job.id = next_id_++;
    if (voxels) voxels_.push_back(std::move(voxels));
    if (job.offscreen) {
      offscreen_job_ = std::move(job);
    } else {
      view_job_ = std::move(job);
      cancel_view_ = true;  // the full pass in flight, if any, is out of date
    }
  }
  wake_.notify_one();
}

void RenderController::request_view(Mode mode, SteadyClock::time_point event_time) {
  Job job = snapshot();
  job.mode = mode;
  job.requested = event_time;
  post(std::move(job));
}

std::uint64_t RenderController::request_offscreen(const Camera& camera) {
  Job job = snapshot();
  job.offscreen = true;
  job.camera = camera;
  job.requested = SteadyClock::now();
  std::uint64_t id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id = next_id_;
  }
  post(std::move(job));
  return id;
}

void RenderController::cancel_offscreen() { cancel_offscreen_ = true; }

std::uint64_t RenderController::last_request() {
  std::lock_guard<std::mutex> lock(mutex_);
  return next_id_ - 1;
}

void RenderController::run() {
  for (;;) {
    Job job;
    std::vector<std::shared_ptr<PendingVoxels>> voxels;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || offscreen_job_ || view_job_; });
      if (quit_) return;
      if (offscreen_job_) {
        job = std::move(*offscreen_job_);
        offscreen_job_.reset();
        cancel_offscreen_ = false;
      } else {
        job = std::move(*view_job_);
        view_job_.reset();
        cancel_view_ = false;
      }
      voxels.swap(voxels_);
    }
    job.taken = SteadyClock::now();
    for (auto& v : voxels) {
      if (v->replace_volume) scene_.volume = std::move(v->volume);
      if (v->replace_labels) scene_.labels = std::move(v->labels);
      cache_.invalidate_volume();
    }
    voxels.clear();  // the old volume's memory goes here, on the worker

    std::string error;
    auto settings = render_settings_from(job.description.render);
    if (!settings) error = settings.error();
    else if (!apply(job, error)) settings = Error{error};
    if (!settings) {
      const QString message = QString::fromStdString(error);
      const std::uint64_t id = job.id;
      if (job.offscreen)
        QMetaObject::invokeMethod(this, [this, id, message] { Q_EMIT offscreenFailed(id, message); }, Qt::QueuedConnection);
      else
        QMetaObject::invokeMethod(this, [this, message] { Q_EMIT viewFailed(message); }, Qt::QueuedConnection);
      continue;
    }
    settings->threads = threads_;
    settings->cache = &cache_;
    settings->prepared_faces = &faces_;
    if (job.offscreen) render_offscreen(job, *settings);
    else render_view(job, *settings);
  }
}

bool RenderController::apply(const Job& job, std::string& error) {
  apply_tables(job.description, scene_);
  if (!meshes_placed_ || job.description.objects != placed_objects_ || job.geometry != placed_geometry_ ||
      job.beams != placed_beams_ || job.rt_geometry != placed_rt_geometry_) {
    std::vector<const TriangleMesh*> geometry;
    for (const auto& g : job.geometry) geometry.push_back(g.get());
    scene_.meshes = place_objects(job.description, geometry);
    for (const auto& g : job.rt_geometry) scene_.meshes.push_back(*g);
    scene_.beams = job.beams;
    update_beam_surfaces(scene_);
    placed_objects_ = job.description.objects;
    placed_geometry_ = job.geometry;
    placed_beams_ = job.beams;
    placed_rt_geometry_ = job.rt_geometry;
    meshes_placed_ = true;
    if (error = scene_.validate(); !error.empty()) {
      meshes_placed_ = false;
      return false;
    }
    faces_ = prepare_faces(scene_.meshes);
  }
  if (error = scene_.validate(/*mesh_geometry=*/false); !error.empty()) return false;
  return true;
}

double RenderController::pixel_size_mm(const Camera& camera) const {
  const BoundingSphere b = scene_bounds(scene_, &faces_);
  const View v = make_view(camera, b.center, b.radius_mm);
  if (camera.projection == Projection::parallel) return v.pixel_size_mm;
  return glm::length(b.center - v.eye) / v.focal_px;
}

void RenderController::render_view(const Job& job, const RenderSettings& base) {
  const Camera full = job.camera;
  FrameInfo info;
  info.request = job.id;
  info.requested = job.requested;
  info.started = job.taken;
  info.camera = full;
  info.pixel_size_mm = pixel_size_mm(full);

  if (job.mode != Mode::full_only) {
    // The reduced frame is never cancelled: under a stream of mouse moves each one would cancel
    // the last, and nothing would be shown.
    const int f = preview_factor_.load();
    Camera small = full;
    small.width = std::max(1, (full.width + f - 1) / f);
    small.height = std::max(1, (full.height + f - 1) / f);
    RenderSettings s = base;
    s.cancel = nullptr;
    Image image;
    auto stats = render(scene_, small, s, image);
    if (!stats) {
      const QString message = QString::fromStdString(stats.error());
      QMetaObject::invokeMethod(this, [this, message] { Q_EMIT viewFailed(message); }, Qt::QueuedConnection);
      return;
    }
    if (stats->render_ms > 1.1 * kPreviewTargetMs && f < kMaxPreviewFactor) preview_factor_ = f + 1;
    else if (stats->render_ms < 0.35 * kPreviewTargetMs && f > kMinPreviewFactor) preview_factor_ = f - 1;
    display_ = to_qimage(image).scaled(full.width, full.height, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
    FrameInfo p = info;
    fill_info(p, *stats);
    p.kind = FrameInfo::Kind::preview;
    p.preview_factor = f;
    p.fraction_done = 0.0;
    p.posted = SteadyClock::now();
    QMetaObject::invokeMethod(this, [this, img = display_, p] { Q_EMIT frameReady(img, p); }, Qt::QueuedConnection);
    if (job.mode == Mode::preview_only) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (view_job_ || offscreen_job_) return;  // already out of date
  }

  if (display_.width() != full.width || display_.height() != full.height) {
    display_ = QImage(full.width, full.height, QImage::Format_RGB888);
    const glm::vec3 bg = scene_.background;
    display_.fill(QColor::fromRgbF(bg.r, bg.g, bg.b));
  }
  const BoundingSphere bounds = scene_bounds(scene_, &faces_);
  const View view = make_view(full, bounds.center, bounds.radius_mm);
  const std::size_t total_tiles =
      render_tiles(projected_scene_bounds(scene_, view, &faces_), full.width, full.height, base).size();

  Image image;
  std::mutex tiles_mutex;
  std::size_t tiles_done = 0;
  auto last_post = SteadyClock::now();
  RenderSettings s = base;
  s.cancel = &cancel_view_;
  s.on_tile = [&](const Tile& t) {
    std::lock_guard<std::mutex> lock(tiles_mutex);
    for (int y = t.y0; y <= t.y1; ++y) {
      uchar* row = display_.scanLine(y);
      for (int x = t.x0; x <= t.x1; ++x) {
        const glm::vec4& px = image.at(x, y);
        for (int c = 0; c < 3; ++c) row[3 * x + c] = to_channel8(px[c]);
      }
    }
    ++tiles_done;
    const auto now = SteadyClock::now();
    if (now - last_post >= kPartialInterval && tiles_done < total_tiles) {
      last_post = now;
      FrameInfo p = info;
      p.kind = FrameInfo::Kind::partial;
      p.width = full.width;
      p.height = full.height;
      p.fraction_done = total_tiles ? double(tiles_done) / double(total_tiles) : 1.0;
      p.posted = now;
      QMetaObject::invokeMethod(this, [this, img = display_.copy(), p] { Q_EMIT frameReady(img, p); },
                                Qt::QueuedConnection);
    }
  };
  auto stats = render(scene_, full, s, image);
  if (!stats) {
    if (cancel_view_) return;  // a newer request took over
    const QString message = QString::fromStdString(stats.error());
    QMetaObject::invokeMethod(this, [this, message] { Q_EMIT viewFailed(message); }, Qt::QueuedConnection);
    return;
  }
  display_ = to_qimage(image);
  fill_info(info, *stats);
  info.kind = FrameInfo::Kind::full;
  info.fraction_done = 1.0;
  info.posted = SteadyClock::now();
  QMetaObject::invokeMethod(this, [this, img = display_, info] { Q_EMIT frameReady(img, info); },
                            Qt::QueuedConnection);
}

void RenderController::render_offscreen(const Job& job, const RenderSettings& base) {
  const std::uint64_t id = job.id;
  FrameInfo info;
  info.request = id;
  info.requested = job.requested;
  info.camera = job.camera;
  info.pixel_size_mm = pixel_size_mm(job.camera);
  const BoundingSphere bounds = scene_bounds(scene_, &faces_);
  const View view = make_view(job.camera, bounds.center, bounds.radius_mm);
  const std::size_t total_tiles =
      render_tiles(projected_scene_bounds(scene_, view, &faces_), job.camera.width, job.camera.height, base).size();
  std::atomic<std::size_t> tiles_done{0};
  std::atomic<std::int64_t> last_post_ns{0};
  const auto start = SteadyClock::now();
  RenderSettings s = base;
  s.cancel = &cancel_offscreen_;
  s.on_tile = [&](const Tile&) {
    const std::size_t done = ++tiles_done;
    const std::int64_t now_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now() - start).count();
    std::int64_t last = last_post_ns.load();
    if (now_ns - last >= 50'000'000 && last_post_ns.compare_exchange_strong(last, now_ns)) {
      const double fraction = total_tiles ? double(done) / double(total_tiles) : 1.0;
      QMetaObject::invokeMethod(this, [this, id, fraction] { Q_EMIT offscreenProgress(id, fraction); },
                                Qt::QueuedConnection);
    }
  };
  auto image = std::make_shared<Image>();
  auto stats = render(scene_, job.camera, s, *image);
  if (!stats) {
    const QString message = QString::fromStdString(stats.error());
    QMetaObject::invokeMethod(this, [this, id, message] { Q_EMIT offscreenFailed(id, message); }, Qt::QueuedConnection);
    return;
  }
  fill_info(info, *stats);
  std::shared_ptr<const Image> done = std::move(image);
  QMetaObject::invokeMethod(this, [this, id, done, info] { Q_EMIT offscreenDone(id, done, info); },
                            Qt::QueuedConnection);
}

}  // namespace rvx::gui
