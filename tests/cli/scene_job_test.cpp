// Scene description <-> render job: the option table's parsers check a scene's choices, and
// options over a scene change its view, never what it loads.
#include <gtest/gtest.h>

#include "cli/options.h"
#include "cli/scene_job.h"

namespace rvx {
namespace {

TEST(SceneJob, RenderChoicesRoundTrip) {
  RenderChoices c;
  c.method = "brute";
  c.intersect = "watertight";
  c.cells = 64;
  c.step_mm = 0.25;
  c.ert_threshold = 0.9;
  c.opacity_correction = false;
  c.empty_space_skipping = false;
  c.shading = true;
  c.refine_px = 4;
  c.refine_tolerance_levels = 6.0;
  auto s = render_settings_from(c);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s->method, SurfaceMethod::brute);
  EXPECT_EQ(s->refine_px, 4);
  EXPECT_EQ(s->refine_tolerance_levels, 6.0);
  EXPECT_EQ(s->intersect, IntersectTest::watertight);
  EXPECT_TRUE(render_choices_from(*s) == c);
}

TEST(SceneJob, BadChoicesNameTheSceneField) {
  RenderChoices c;
  c.method = "octree";
  auto s = render_settings_from(c);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error(), "render.method: expected brute, rects or grid, got 'octree'");
  c = {};
  c.step_mm = -1.0;
  s = render_settings_from(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("render.step_mm"), std::string::npos) << s.error();
  c = {};
  c.refine_px = 3;
  s = render_settings_from(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("render.refine_px"), std::string::npos) << s.error();
}

TEST(SceneJob, OptionsOverASceneChangeTheViewNotTheData) {
  SceneDescription d;
  d.camera.azimuth_deg = 40.0;
  d.camera.width = 300;
  d.render.method = "rects";
  auto start = job_from_description(d);
  ASSERT_TRUE(start.ok());
  auto job = parse_render_args({"--scene", "x.rvxscene", "--size", "64x32", "--shading", "-o", "a.png"},
                               OptionScope::render, &start.value());
  ASSERT_TRUE(job.ok()) << job.error();
  EXPECT_EQ(job->camera.width, 64);
  EXPECT_EQ(job->camera.azimuth_deg, 40.0);  // kept from the scene
  EXPECT_EQ(job->settings.method, SurfaceMethod::rects);
  EXPECT_TRUE(job->settings.shading);
  EXPECT_EQ(job->output_path, "a.png");
  store_view(*job, d);
  EXPECT_EQ(d.camera.width, 64);
  EXPECT_TRUE(d.render.shading);

  auto refused = parse_render_args({"--scene", "x.rvxscene", "--tf", "ct-bone"}, OptionScope::render, &start.value());
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("--tf: cannot be combined with --scene"), std::string::npos) << refused.error();
}

TEST(SceneJob, ApplicationOptionsOnlyInTheApplication) {
  EXPECT_FALSE(parse_render_args({"--screenshot", "a.png"}).ok());
  auto app = parse_render_args({"--screenshot", "a.png", "--window-shot", "b.png"}, OptionScope::application);
  ASSERT_TRUE(app.ok()) << app.error();
  EXPECT_EQ(app->screenshot_path, "a.png");
  EXPECT_EQ(app->window_shot_path, "b.png");
  EXPECT_EQ(render_options_usage().find("--screenshot"), std::string::npos);
  EXPECT_NE(render_options_usage(OptionScope::application).find("--screenshot"), std::string::npos);
}

TEST(SceneJob, PanOption) {
  auto job = parse_render_args({"--pan", "12.5,-3"});
  ASSERT_TRUE(job.ok()) << job.error();
  EXPECT_EQ(job->camera.pan_mm, glm::dvec2(12.5, -3.0));
  EXPECT_FALSE(parse_render_args({"--pan", "12"}).ok());
  EXPECT_FALSE(parse_render_args({"--pan", "a,b"}).ok());
}

}  // namespace
}  // namespace rvx
