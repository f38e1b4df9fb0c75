#pragma once
// Owns the render worker thread and the one copy of the scene the caster reads. The UI thread
// only posts requests (a snapshot of the model's description) and receives frames; it never waits
// for the worker.
//
// Progressive view frames: a reduced frame first (every f-th ray in each direction: the same view
// at 1/f of the size, f adapted so it takes about 20 ms), shown scaled up; then the full frame,
// rendered centre-out tile by tile, shown as its tiles finish (at most every 33 ms) over the
// reduced one. A newer request cancels the frame in flight between two tiles.
//
// Offscreen frames (export, --screenshot) render at their own size after the view frame in
// flight, with their own progress and cancellation.
#include <QImage>
#include <QObject>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "gui/scene_model.h"
#include "render/caster.h"
#include "render/frame_cache.h"
#include "render/image.h"
#include "render/surface/prepared_faces.h"

namespace rvx::gui {

using SteadyClock = std::chrono::steady_clock;

struct FrameInfo {
  enum class Kind { preview, partial, full };
  Kind kind = Kind::full;
  std::uint64_t request = 0;
  SteadyClock::time_point requested{};  // when the interaction that asked for it happened
  // When the worker took the request, and when it handed this frame to the UI thread (for the
  // interaction bench's breakdown of the latency).
  SteadyClock::time_point started{}, posted{};
  int width = 0, height = 0;            // of the frame rendered (a preview's is reduced)
  int preview_factor = 1;
  double fraction_done = 1.0;           // partial frames: the share of tiles finished
  double render_ms = 0.0;
  std::uint64_t rays = 0, ray_face_tests = 0, intercepted_faces = 0;
  std::uint64_t faces = 0;
  double pixel_size_mm = 0.0;           // at the scene centre, per full-size pixel
  Camera camera;                        // the camera (full size) the frame shows
};

class RenderController : public QObject {
  Q_OBJECT
 public:
  enum class Mode {
    preview_then_full,  // a change: reduced frame at once, then refinement
    preview_only,       // while dragging: the reduced frame only
    full_only,          // the mouse stopped: refine what the last preview showed
  };

  explicit RenderController(SceneModel* model, QObject* parent = nullptr);
  ~RenderController() override;

  // A frame of the model's scene as it is now. `event_time`: when the user acted.
  void request_view(Mode mode, SteadyClock::time_point event_time = SteadyClock::now());
  // A full frame of the model's scene seen by `camera` at the camera's size; frames arrive by
  // offscreenDone/offscreenFailed. Returns its id.
  std::uint64_t request_offscreen(const Camera& camera);
  void cancel_offscreen();

  // Worker threads for the caster (0: all cores).
  void set_threads(int threads) { threads_ = threads; }
  int preview_factor() const { return preview_factor_.load(); }
  // The id of the last request posted (frames carry the id of the request they answer).
  std::uint64_t last_request();

 Q_SIGNALS:
  void frameReady(const QImage& image, const rvx::gui::FrameInfo& info);
  void viewFailed(const QString& message);
  void offscreenProgress(quint64 id, double fraction);
  void offscreenDone(quint64 id, std::shared_ptr<const rvx::Image> image, const rvx::gui::FrameInfo& info);
  void offscreenFailed(quint64 id, const QString& message);

 private:
  struct Job {
    std::uint64_t id = 0;
    bool offscreen = false;
    Mode mode = Mode::preview_then_full;
    SteadyClock::time_point requested{}, taken{};  // taken: by the worker
    SceneDescription description;
    std::vector<std::shared_ptr<const TriangleMesh>> geometry;
    std::vector<Beam> beams;
    std::vector<std::shared_ptr<const TriangleMesh>> rt_geometry;
    Camera camera;
  };

  Job snapshot() const;
  void post(Job job);
  void run();
  void take_voxels();
  bool apply(const Job& job, std::string& error);
  void render_view(const Job& job, const RenderSettings& settings);
  void render_offscreen(const Job& job, const RenderSettings& settings);
  double pixel_size_mm(const Camera& camera) const;

  SceneModel* model_;
  int threads_ = 0;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> view_job_, offscreen_job_;
  std::vector<std::shared_ptr<PendingVoxels>> voxels_;
  bool quit_ = false;
  std::atomic<bool> cancel_view_{false}, cancel_offscreen_{false};
  std::uint64_t next_id_ = 1;

  // Worker state: touched by the worker thread only.
  Scene scene_;
  std::vector<std::shared_ptr<const TriangleMesh>> placed_geometry_;
  std::vector<SceneObject> placed_objects_;
  std::vector<Beam> placed_beams_;
  std::vector<std::shared_ptr<const TriangleMesh>> placed_rt_geometry_;
  bool meshes_placed_ = false;
  PreparedFaces faces_;
  FrameCache cache_;
  std::atomic<int> preview_factor_{4};
  QImage display_;  // what the view shows now, at full size: the base partial frames paint over

  std::thread worker_;
};

}  // namespace rvx::gui
