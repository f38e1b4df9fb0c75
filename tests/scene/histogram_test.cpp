// Histograms, Otsu's threshold and the automatic table that reads them.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/classification.h"
#include "scene/histogram.h"

namespace rvx {
namespace {

Volume volume_of(std::vector<std::uint16_t> values, const char* modality = "MR") {
  Volume v;
  v.geometry.dims = {int(values.size()), 1, 1};
  v.voxels = std::move(values);
  v.modality = modality;
  return v;
}

TEST(Histogram, IntegerVolumesGetOneBinPerValue) {
  const Histogram h = volume_histogram(volume_of({0, 0, 1, 3, 3, 3}), 256);
  ASSERT_EQ(h.counts.size(), 4u);  // values 0..3
  EXPECT_EQ(h.counts[0], 2u);
  EXPECT_EQ(h.counts[1], 1u);
  EXPECT_EQ(h.counts[2], 0u);
  EXPECT_EQ(h.counts[3], 3u);
  EXPECT_DOUBLE_EQ(h.lo, -0.5);
  EXPECT_DOUBLE_EQ(h.bin_width(), 1.0);
  EXPECT_EQ(h.bin_of(3.0), 3u);
  EXPECT_EQ(h.total(), 6u);
}

TEST(Histogram, WideRangesShareBinsAndTheMaximumFallsInTheLast) {
  Volume v;
  v.geometry.dims = {5, 1, 1};
  v.voxels = std::vector<float>{0.f, 0.25f, 0.5f, 0.75f, 1.f};
  const Histogram h = volume_histogram(v, 4);
  ASSERT_EQ(h.counts.size(), 4u);
  EXPECT_EQ(h.counts[0], 1u);
  EXPECT_EQ(h.counts[1], 1u);
  EXPECT_EQ(h.counts[2], 1u);
  EXPECT_EQ(h.counts[3], 2u);  // 0.75 and the maximum 1.0
}

TEST(Histogram, PercentileInterpolatesInsideTheCrossingBin) {
  Histogram h;
  h.lo = 0.0;
  h.hi = 10.0;
  h.counts = {10, 0, 0, 0, 10, 0, 0, 0, 0, 0};  // bins of width 1
  EXPECT_DOUBLE_EQ(h.percentile(0.25), 0.5);   // half way through bin 0
  EXPECT_DOUBLE_EQ(h.percentile(0.75), 4.5);   // half way through bin 4
  EXPECT_DOUBLE_EQ(h.percentile(0.5, 1), 4.5);  // counting from bin 1: bin 4 holds all 10
}

TEST(Histogram, OtsuSplitsTwoClasses) {
  // 90 background voxels at 0..2, 30 tissue voxels at 40..44.
  std::vector<std::uint16_t> values;
  for (int i = 0; i < 90; ++i) values.push_back(std::uint16_t(i % 3));
  for (int i = 0; i < 30; ++i) values.push_back(std::uint16_t(40 + i % 5));
  const Histogram h = volume_histogram(volume_of(values), 256);
  const double threshold = h.bin_start(otsu_threshold_bin(h));
  EXPECT_GT(threshold, 2.0);
  EXPECT_LE(threshold, 40.0);
}

TEST(DefaultTable, MrTableComesFromTheTissueNotTheRawRange) {
  // An MR-like volume: background 0..9, tissue 40..80, a few bright voxels at 1000 (vessels,
  // fat): the old rule started the ramp at 20 % of the range (200) and the tissue stayed black.
  std::vector<std::uint16_t> values;
  for (int i = 0; i < 5000; ++i) values.push_back(std::uint16_t(i % 10));
  for (int i = 0; i < 4000; ++i) values.push_back(std::uint16_t(40 + i % 41));
  for (int i = 0; i < 5; ++i) values.push_back(1000);
  const TransferFunction tf = default_transfer_function(volume_of(values));
  ASSERT_EQ(tf.validate(), "");
  // Background transparent, tissue (its median is 60) visibly opaque.
  EXPECT_EQ(tf.evaluate(5.0).a, 0.f);
  EXPECT_GT(tf.evaluate(60.0).a, 0.04f);
  // The old table gave the tissue nothing.
  EXPECT_EQ(default_transfer_function(0.0, 1000.0, "MR").evaluate(60.0).a, 0.f);
}

TEST(DefaultTable, CtKeepsTheHounsfieldTable) {
  Volume v;
  v.geometry.dims = {3, 1, 1};
  v.voxels = std::vector<std::int16_t>{-1024, 40, 1500};
  v.modality = "CT";
  EXPECT_EQ(default_transfer_function(v), default_transfer_function(-1024.0, 1500.0, "CT"));
}

}  // namespace
}  // namespace rvx
