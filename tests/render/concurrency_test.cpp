// Frames rendered on several std::threads at once (as the application renders on a worker while
// the window thread cancels): the shared state of the caster (tables, caches, statics) must not
// race. Each frame runs on one thread of its own TBB arena (threads = 1), so this test is
// meaningful under ThreadSanitizer even with the uninstrumented system TBB (docs/robustness.md).
#include <gtest/gtest.h>

#include <tbb/task_scheduler_observer.h>

#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include "render/caster.h"
#include "render/frame_cache.h"
#include "scene/demo_scene.h"

namespace rvx {

TEST(Concurrency, FramesOnSeveralThreadsMatchOneThread) {
  const Scene scene = make_demo_scene();
  Camera cam;
  cam.width = cam.height = 48;
  cam.azimuth_deg = 25.0;
  RenderSettings one;
  one.threads = 1;
  Image reference;
  ASSERT_TRUE(render(scene, cam, one, reference).ok());

  constexpr int kThreads = 3;
  std::vector<Image> images(kThreads);
  std::vector<int> failures(kThreads, 0);
  std::vector<std::thread> workers;
  for (int t = 0; t < kThreads; ++t)
    workers.emplace_back([&, t] {
      FrameCache cache;  // reused across this thread's frames, as the application does
      RenderSettings s = one;
      s.cache = &cache;
      for (int frame = 0; frame < 3; ++frame)
        if (!render(scene, cam, s, images[std::size_t(t)]).ok()) ++failures[std::size_t(t)];
    });
  // Meanwhile a frame that another thread cancels.
  std::atomic<bool> cancel{false};
  std::thread canceller([&] { cancel.store(true); });
  RenderSettings c = one;
  c.cancel = &cancel;
  Image cancelled;
  (void)render(scene, cam, c, cancelled);  // finished or cancelled: either is fine, no race
  canceller.join();
  for (auto& w : workers) w.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(failures[std::size_t(t)], 0);
    ASSERT_EQ(images[std::size_t(t)].pixels.size(), reference.pixels.size());
    EXPECT_EQ(std::memcmp(images[std::size_t(t)].pixels.data(), reference.pixels.data(),
                          reference.pixels.size() * sizeof(glm::vec4)),
              0)
        << "thread " << t;
  }
}

// threads = 1 runs the whole frame on the calling thread: the preparation too (the empty-space
// bricks, the surface cells use parallel_for). It ran in the caller's arena before, so TBB's
// workers joined it whatever settings.threads said (TSan reported their accesses as races with
// the uninstrumented TBB). The observer sees every worker entering the caller's (default) arena.
TEST(Concurrency, OneThreadStartsNoTbbWorkerInTheCallersArena) {
  struct WorkerCount : tbb::task_scheduler_observer {
    std::atomic<int> entries{0};
    void on_scheduler_entry(bool is_worker) override {
      if (is_worker) ++entries;
    }
  } observer;
  observer.observe(true);
  const Scene scene = make_demo_scene();
  Camera cam;
  cam.width = cam.height = 32;
  RenderSettings one;
  one.threads = 1;
  for (int frame = 0; frame < 3; ++frame) {
    FrameCache cache;  // a new cache: the bricks are built in every frame
    one.cache = &cache;
    Image image;
    ASSERT_TRUE(render(scene, cam, one, image).ok());
  }
  observer.observe(false);
  EXPECT_EQ(observer.entries.load(), 0);
}

}  // namespace rvx
