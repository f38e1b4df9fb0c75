// The chart's Pareto front and SVG, and the study's configurations and CSV.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bench/chart_svg.h"
#include "bench/speed_accuracy.h"
#include "scene/demo_scene.h"

namespace rvx {
namespace {

TEST(Chart, ParetoFrontKeepsPointsNoOtherBeatsInBoth) {
  //            0    1    2    3    4    5
  const std::vector<double> x = {1.0, 2.0, 3.0, 0.5, 2.5, 4.0};
  const std::vector<double> y = {5.0, 3.0, 4.0, 9.0, 1.0, 1.0};
  // 3 (smallest x), 0, 1, 4 (beats 2 and ties 5 in y at smaller x).
  EXPECT_EQ(pareto_front(x, y), (std::vector<std::size_t>{3, 0, 1, 4}));
}

TEST(Chart, SvgHasPanelsPointsLabelsAndLegend) {
  Chart c;
  c.title = "t <&>";
  ChartPanel p;
  p.title = "panel";
  p.x_label = "error (%)";
  p.y_label = "time (ms)";
  p.points = {{0.1, 10, "a", {}}, {1.0, 5, "b", {}}, {2.0, 8, "c", {}}};
  c.panels = {p};
  c.legend = {{"step 1", {}, false}};
  const std::string svg = chart_to_svg(c);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("t &lt;&amp;&gt;"), std::string::npos);
  EXPECT_NE(svg.find(">error (%)<"), std::string::npos);
  EXPECT_NE(svg.find(">time (ms)<"), std::string::npos);
  EXPECT_NE(svg.find(">step 1<"), std::string::npos);
  for (const char* l : {">a<", ">b<", ">c<"}) EXPECT_NE(svg.find(l), std::string::npos) << l;
  EXPECT_NE(svg.find("<polyline"), std::string::npos);  // the front: a and b (c is beaten by b)
  std::size_t rings = 0;
  for (std::size_t at = 0; (at = svg.find("r=\"9\"", at)) != std::string::npos; ++at) ++rings;
  EXPECT_EQ(rings, 2u);
}

// 60 with the default classification (auto) and phase, 5 steps for each of point/pre-integrated
// x fixed phase/jitter, and adaptive with jitter.
TEST(SpeedAccuracy, NinetyFiveConfigurationsEachOnce) {
  const auto configs = speed_accuracy_configs();
  ASSERT_EQ(configs.size(), 95u);
  std::vector<std::string> labels;
  for (const auto& c : configs) labels.push_back(c.label());
  std::sort(labels.begin(), labels.end());
  EXPECT_EQ(std::unique(labels.begin(), labels.end()), labels.end());
  EXPECT_EQ(configs.front().label(), "4v oc 1.0 auto jit");
  EXPECT_EQ(configs[84].label(), "1/4v oc ess .99 adapt jit");
  EXPECT_EQ(configs[85].label(), "1v oc ess .99 auto jit r2t3");  // image-space refinement
  EXPECT_EQ(configs.back().label(), "1/2v oc ess .99 auto jit r4t6");
  const auto quick = speed_accuracy_quick_configs();
  ASSERT_EQ(quick.size(), 20u);
  EXPECT_EQ(quick.back().label(), "1/2v oc ess .99 auto jit r4t3");
  labels.clear();
  for (const auto& c : quick) labels.push_back(c.label());
  std::sort(labels.begin(), labels.end());
  EXPECT_EQ(std::unique(labels.begin(), labels.end()), labels.end());
}

// The ring metric: a pattern shared by neighbours (rings of period 8 px) counts, an error that
// alternates pixel to pixel gives a negative value, a constant bias (taken out by the local mean)
// nothing.
TEST(SpeedAccuracy, RingMetricSeparatesRingsFromPixelNoise) {
  const int n = 64;
  Image ref(n, n, glm::vec4(0.5f, 0.5f, 0.5f, 1.f));
  auto with = [&](auto&& err) {
    Image img = ref;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) img.at(x, y) += glm::vec4(glm::vec3(err(x, y)), 0.f);
    return speed_accuracy_error(img, ref);
  };
  const double pi = 3.14159265358979323846;
  const ImageErrorPct rings = with([&](int x, int y) {
    return 0.01f * float(std::cos(2.0 * pi * std::hypot(x - 32.0, y - 32.0) / 8.0));
  });
  const ImageErrorPct noise = with([](int x, int y) { return (x + y) % 2 ? 0.01f : -0.01f; });
  const ImageErrorPct bias = with([](int, int) { return 0.01f; });
  EXPECT_NEAR(rings.rmse, 100.0 * 0.01 / std::sqrt(2.0), 0.05);
  EXPECT_GT(rings.ring, 0.4);   // most of the ring's 0.71 % RMS
  EXPECT_LT(noise.ring, -0.5);  // the checkerboard: neighbours opposite
  EXPECT_NEAR(noise.rmse, 1.0, 1e-4);
  EXPECT_NEAR(bias.ring, 0.0, 1e-4);
  EXPECT_NEAR(bias.rmse, 1.0, 1e-4);
}

TEST(SpeedAccuracy, SmallStudyOnDemoChecksItself) {
  SpeedAccuracyOptions opt;
  opt.camera.width = opt.camera.height = 20;
  opt.repeats = 1;
  opt.configs = {{1.0, true, false, 1.0}, {1.0, true, true, 1.0}, {1.0, true, false, 0.9},
                 {1.0, true, true, 0.9}, {0.25, true, false, 1.0}};
  auto rows = measure_speed_accuracy("demo", make_demo_scene(), opt);
  ASSERT_TRUE(rows.ok()) << rows.error();
  ASSERT_EQ(rows->size(), 5u);
  for (const auto& r : *rows) {
    EXPECT_TRUE(r.same_as_without_ess) << r.config.label();
    EXPECT_LE(r.ert_change_pct, 100.0 * (1.0 - r.config.ert) + 1e-3) << r.config.label();
    EXPECT_GT(r.rmse_pct, 0.0);
  }
  EXPECT_LT((*rows)[4].rmse_pct, (*rows)[0].rmse_pct);  // finer step, smaller error
  const std::string csv = speed_accuracy_csv(*rows);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
}

}  // namespace
}  // namespace rvx
