// Trilinear sampling and the classification table lookup, against independently computed values.
// The 8-bit sampler has a vectorised path (volume_sampler.h); the float sampler is plain scalar
// code, so on the same voxel values the two must agree bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "render/volume/classification_lut.h"
#include "render/volume/four_samples.h"
#include "render/volume/volume_sampler.h"

namespace rvx {
namespace {

Volume u8_volume(glm::ivec3 dims, std::mt19937& rng) {
  Volume v;
  v.geometry.dims = dims;
  std::vector<std::uint8_t> voxels(v.geometry.voxel_count());
  std::uniform_int_distribution<int> value(0, 255);
  for (auto& x : voxels) x = std::uint8_t(value(rng));
  v.voxels = std::move(voxels);
  return v;
}

Volume as_float(const Volume& v) {
  Volume f;
  f.geometry = v.geometry;
  const auto& src = std::get<std::vector<std::uint8_t>>(v.voxels);
  f.voxels = std::vector<float>(src.begin(), src.end());
  return f;
}

// Trilinear interpolation in double from the definition: weights (1 - f, f) per axis over the
// clamped cell.
double reference(const Volume& v, glm::dvec3 p) {
  const glm::ivec3 n = v.geometry.dims;
  double value = 0.0;
  int base[3];
  double frac[3];
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp(p[a], 0.0, double(n[a] - 1));
    base[a] = std::min(int(x), std::max(n[a] - 2, 0));
    frac[a] = x - base[a];
  }
  for (int c = 0; c < 8; ++c) {
    double w = 1.0;
    int idx[3];
    for (int a = 0; a < 3; ++a) {
      const int up = (c >> a) & 1;
      idx[a] = std::min(base[a] + up, n[a] - 1);
      w *= up ? frac[a] : 1.0 - frac[a];
    }
    value += w * v.value(idx[0], idx[1], idx[2]);
  }
  return value;
}

TEST(VolumeSampler, EightBitAgreesBitwiseWithFloatAndWithTheDefinition) {
  std::mt19937 rng(7);
  // Includes one-voxel axes (no neighbour along them) and a one-voxel-wide x (the scalar path).
  for (const glm::ivec3 dims : {glm::ivec3(7, 5, 6), glm::ivec3(2, 2, 2), glm::ivec3(9, 1, 4),
                                glm::ivec3(5, 6, 1), glm::ivec3(1, 4, 3), glm::ivec3(1, 1, 1)}) {
    const Volume u8 = u8_volume(dims, rng);
    const Volume f32 = as_float(u8);
    const VolumeSampler<std::uint8_t> a(u8);
    const VolumeSampler<float> b(f32);
    std::uniform_real_distribution<float> coord(-1.5f, 1.5f);
    for (int i = 0; i < 2000; ++i) {
      const glm::vec3 p(coord(rng) * float(dims.x), coord(rng) * float(dims.y), coord(rng) * float(dims.z));
      const float va = a.sample(p), vb = b.sample(p);
      std::uint32_t ba, bb;
      std::memcpy(&ba, &va, 4);
      std::memcpy(&bb, &vb, 4);
      ASSERT_EQ(ba, bb) << dims.x << "x" << dims.y << "x" << dims.z << " at " << p.x << "," << p.y << "," << p.z;
      ASSERT_NEAR(va, reference(u8, glm::dvec3(p)), 1e-3) << dims.x << "x" << dims.y << "x" << dims.z;
    }
  }
}

#if defined(__SSE2__)
// The 8-bit volume (type 0) or the same grid as 16-bit voxels, signed (type 1: values
// -32000 .. 32000) or unsigned (type 2): the voxel types of the four-lane path.
Volume four_lane_type(Volume volume, int type) {
  const auto& bytes = std::get<std::vector<std::uint8_t>>(volume.voxels);
  if (type == 1) {
    std::vector<std::int16_t> v(bytes.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::int16_t((int(bytes[i]) - 128) * 250);
    volume.voxels = std::move(v);
  } else if (type == 2) {
    std::vector<std::uint16_t> v(bytes.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::uint16_t(int(bytes[i]) * 257);
    volume.voxels = std::move(v);
  }
  return volume;
}

// The four-lane path of the compositor (locate4, interpolate4, index4) against the scalar
// sample position, locate(), interpolate() and index(), lane by lane, bit for bit.
TEST(VolumeSampler, FourLanePathAgreesBitwiseWithScalar) {
  std::mt19937 rng(5);
  TransferFunction tf;
  tf.points = {{20.0, {0, 0, 0, 0}}, {90.0, {1, 0.5f, 0.2f, 0.4f}}, {240.0, {1, 1, 1, 0.9f}}};
  const ClassificationLut lut(tf, 0.5);
  for (const glm::ivec3 dims : {glm::ivec3(7, 5, 6), glm::ivec3(2, 2, 2), glm::ivec3(9, 1, 4), glm::ivec3(30, 20, 25)})
    for (int type = 0; type < 3; ++type) {
    const Volume volume = four_lane_type(u8_volume(dims, rng), type);
    auto check = [&](const auto& sampler) {
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    for (int i = 0; i < 2000; ++i) {
      // Rays starting around the volume (some samples fall outside and are clamped).
      const glm::vec3 o(u(rng) * 1.5f * float(dims.x), u(rng) * 1.5f * float(dims.y), u(rng) * 1.5f * float(dims.z));
      const glm::vec3 d(u(rng), u(rng), u(rng));
      const float t0 = u(rng) * 3.f, s = 0.05f + std::abs(u(rng));
      const int k = int(std::abs(u(rng)) * 40.f);
      const Cells4 c4 = locate4(sampler.cells, o, d, t0, s, k);
      // The compositor's two-step form (lane 0's cell first, for its brick): the same cells.
      FourSamples two_step(CellLanes(sampler.cells), RayLanes(o, d, t0, s), k);
      const SampleCell lane0 = two_step.lane0();
      two_step.at(CellLanes(sampler.cells));
      for (int l = 0; l < 4; ++l) ASSERT_EQ(two_step.cells.base[l], c4.base[l]) << "lane " << l;
      {
        // These small grids take the offsets in float; the integer offsets are the same.
        CellLanes integer(sampler.cells);
        ASSERT_TRUE(integer.offsets_in_float);
        integer.offsets_in_float = false;
        const Cells4 ci = locate4(integer, RayLanes(o, d, t0, s), k);
        for (int l = 0; l < 4; ++l) ASSERT_EQ(ci.base[l], c4.base[l]) << "lane " << l;
      }
      {
        const SampleCell cell0 = sampler.cells.locate(o + ((t0 + float(k) * s) + 0.5f * s) * d);
        ASSERT_EQ(lane0.i, cell0.i);
        ASSERT_EQ(lane0.j, cell0.j);
        ASSERT_EQ(lane0.k, cell0.k);
      }
      alignas(16) float values[4];
      _mm_store_ps(values, sampler.interpolate4(c4));
      std::uint32_t index[4], offset[4];
      lut.index4(_mm_load_ps(values), index);
      // The point march's byte offsets into the table (finite values: no NaN blend).
      _mm_storeu_si128(reinterpret_cast<__m128i*>(offset),
                       ClassificationLut::byte_offsets4_finite(ClassificationLut::Lanes(lut), _mm_load_ps(values)));
      for (int l = 0; l < 4; ++l) {
        const float seg_start = t0 + float(k + l) * s;
        const float mid = seg_start + 0.5f * s;
        const SampleCell cell = sampler.cells.locate(o + mid * d);
        ASSERT_EQ(c4.base[l], cell.base) << "lane " << l;
        const float v = sampler.interpolate(cell);
        std::uint32_t a, b;
        std::memcpy(&a, &values[l], 4);
        std::memcpy(&b, &v, 4);
        ASSERT_EQ(a, b) << "type " << type << " lane " << l << " value " << values[l] << " vs " << v;
        ASSERT_EQ(index[l], lut.index(v)) << "lane " << l;
        ASSERT_EQ(offset[l], lut.index(v) * sizeof(glm::vec4)) << "lane " << l;
      }
    }
    };
    if (type == 0) check(VolumeSampler<std::uint8_t>(volume));
    if (type == 1) check(VolumeSampler<std::int16_t>(volume));
    if (type == 2) check(VolumeSampler<std::uint16_t>(volume));
    }
}

// The four-lane cell offsets in float (grids of at most 2^24 voxels) and in 32-bit integers
// (larger ones) against the scalar locate(), at the far corners of grids at and beyond the bound,
// where the offsets are largest.
TEST(VolumeSampler, FourLaneCellOffsetsInFloatAndIntegerAgreeWithScalar) {
  ASSERT_TRUE(CellLocator(glm::ivec3(256, 256, 256)).offsets_in_float);
  ASSERT_TRUE(CellLocator(glm::ivec3(4096, 4096, 1)).offsets_in_float);
  ASSERT_FALSE(CellLocator(glm::ivec3(4096, 4096, 2)).offsets_in_float);
  ASSERT_FALSE(CellLocator(glm::ivec3(181, 217, 428)).offsets_in_float);
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> u(-0.2f, 1.2f), w(-1.f, 1.f);
  for (const glm::ivec3 dims : {glm::ivec3(256, 256, 256), glm::ivec3(255, 257, 256), glm::ivec3(4096, 4096, 1),
                                glm::ivec3(181, 217, 428), glm::ivec3(512, 512, 300), glm::ivec3(1024, 1024, 1024)}) {
    const CellLocator cells(dims);
    for (int i = 0; i < 4000; ++i) {
      // Mostly near the far corner (the largest offsets), some anywhere or outside (clamped).
      const float near = i % 4 == 0 ? 1.f : 0.02f;
      const glm::vec3 o((1.f - near * u(rng)) * float(dims.x), (1.f - near * u(rng)) * float(dims.y),
                        (1.f - near * u(rng)) * float(dims.z));
      const glm::vec3 d(w(rng), w(rng), w(rng));
      const float t0 = w(rng), s = 0.05f + std::abs(w(rng));
      const int k = int(std::abs(w(rng)) * 8.f);
      const Cells4 c4 = locate4(cells, o, d, t0, s, k);
      CellLanes integer(cells);
      integer.offsets_in_float = false;
      const Cells4 ci = locate4(integer, RayLanes(o, d, t0, s), k);
      for (int l = 0; l < 4; ++l) {
        const SampleCell cell = cells.locate(o + ((t0 + float(k + l) * s) + 0.5f * s) * d);
        ASSERT_EQ(std::size_t(c4.base[l]), cell.base) << dims.x << "x" << dims.y << "x" << dims.z << " lane " << l;
        ASSERT_EQ(std::size_t(ci.base[l]), cell.base) << dims.x << "x" << dims.y << "x" << dims.z << " lane " << l;
      }
    }
  }
}

// sample4_along (the adaptive march's sub-samples) against locate() and interpolate() one
// at a time, bit for bit, for the four-lane voxel types and for float (the scalar branch), also
// for positions outside the volume (clamped).
TEST(VolumeSampler, FourSamplesAlongAgreeBitwiseWithScalar) {
  std::mt19937 rng(11);
  for (const glm::ivec3 dims : {glm::ivec3(7, 5, 6), glm::ivec3(2, 2, 2), glm::ivec3(30, 20, 25)})
    for (int type = 0; type < 4; ++type) {
      const Volume base = u8_volume(dims, rng);
      const Volume volume = type < 3 ? four_lane_type(base, type) : as_float(base);
      auto check = [&](const auto& sampler) {
        std::uniform_real_distribution<float> u(-0.5f, 1.5f), w(-1.f, 1.f), len(0.f, 0.6f);
        for (int i = 0; i < 1000; ++i) {
          const glm::vec3 p(u(rng) * float(dims.x), u(rng) * float(dims.y), u(rng) * float(dims.z));
          const glm::vec3 d(w(rng), w(rng), w(rng));
          const float l = len(rng);
          const int first = 4 * (i % 3);
          float four[4];
          sampler.sample4_along(p, d, first, l, four);
          for (int j = 0; j < 4; ++j) {
            const float v = sampler.interpolate(sampler.cells.locate(p + ((float(first + j) + 0.5f) * l) * d));
            std::uint32_t a, b;
            std::memcpy(&a, &four[j], 4);
            std::memcpy(&b, &v, 4);
            ASSERT_EQ(a, b) << "type " << type << " lane " << j;
          }
        }
      };
      if (type == 0) check(VolumeSampler<std::uint8_t>(volume));
      if (type == 1) check(VolumeSampler<std::int16_t>(volume));
      if (type == 2) check(VolumeSampler<std::uint16_t>(volume));
      if (type == 3) check(VolumeSampler<float>(volume));
    }
}

// The gradients (shading) against their scalar references, bit for bit, for every four-lane
// voxel type, at positions inside, on the faces (signed zeros) and outside (clamped): gradient()
// and the four lanes against gradient_scalar(), the two-run gradient4 against the six samples
// (gradient_sampled, the formula outside interior cells).
TEST(VolumeSampler, FourLaneGradientAgreesBitwiseWithScalar) {
  std::mt19937 rng(11);
  auto bits = [](const glm::vec3& g) {
    std::uint32_t b[3];
    std::memcpy(b, &g, sizeof b);
    return std::vector<std::uint32_t>(b, b + 3);
  };
  for (const glm::ivec3 dims : {glm::ivec3(7, 5, 6), glm::ivec3(2, 2, 2), glm::ivec3(9, 1, 4), glm::ivec3(5, 6, 1),
                                glm::ivec3(13, 11, 9), glm::ivec3(4, 4, 4)})
    for (int type = 0; type < 3; ++type) {
      const Volume volume = four_lane_type(u8_volume(dims, rng), type);
      auto check = [&](const auto& sampler) {
        std::uniform_real_distribution<float> u(-0.3f, 1.3f);
        const float corner[] = {-0.f, 0.f, 1.f};
        glm::vec3 group[4];
        int interior = 0;
        for (int i = 0; i < 3000; ++i) {
          glm::vec3 p(u(rng) * float(dims.x), u(rng) * float(dims.y), u(rng) * float(dims.z));
          if (i < 27) p = glm::vec3(corner[i % 3], corner[(i / 3) % 3], corner[i / 9]);
          if (i >= 27 && i < 1500) {  // interior cells: positions in [1, n - 2)
            const glm::vec3 f(u(rng), u(rng), u(rng));
            p = glm::vec3(1.f) + glm::clamp(f, 0.f, 0.999f) * glm::max(glm::vec3(dims) - 3.f, 0.f);
          }
          interior += sampler.interior(sampler.cells.locate(p)) ? 1 : 0;
          ASSERT_EQ(bits(sampler.gradient(p)), bits(sampler.gradient_scalar(p)))
              << "type " << type << " at " << p.x << "," << p.y << "," << p.z;
          ASSERT_EQ(bits(sampler.gradient4(p)), bits(sampler.gradient_sampled(p)))
              << "type " << type << " at " << p.x << "," << p.y << "," << p.z;
          // Four at once (the shaded four-sample step): each lane the scalar gradient's bits.
          group[i % 4] = p;
          if (i % 4 == 3) {
            glm::vec3 g[4];
            sampler.gradients4(_mm_setr_ps(group[0].x, group[1].x, group[2].x, group[3].x),
                               _mm_setr_ps(group[0].y, group[1].y, group[2].y, group[3].y),
                               _mm_setr_ps(group[0].z, group[1].z, group[2].z, group[3].z), g);
            for (int l = 0; l < 4; ++l)
              ASSERT_EQ(bits(g[l]), bits(sampler.gradient_scalar(group[l]))) << "type " << type << " lane " << l;
          }
        }
        if (dims == glm::ivec3(13, 11, 9)) {
          EXPECT_GT(interior, 1400);
        }
      };
      if (type == 0) check(VolumeSampler<std::uint8_t>(volume));
      if (type == 1) check(VolumeSampler<std::int16_t>(volume));
      if (type == 2) check(VolumeSampler<std::uint16_t>(volume));
    }
}
#endif

// In interior cells the gradient takes the neighbours' values from the shifted cells with the
// sample's own fractions: the same field values as sampling p +- 1 but for the rounding of
// p +- 1 (a few ulps of the interpolation weights), so within that of the sampled gradient
// (every voxel type, float too; `scale` the voxels' magnitude).
TEST(VolumeSampler, InteriorGradientIsTheSampledOneUpToRounding) {
  std::mt19937 rng(12);
  const glm::ivec3 dims(12, 10, 9);
  const Volume base = u8_volume(dims, rng);
  for (int type = 0; type < 4; ++type) {
    const Volume volume = type < 3 ? four_lane_type(base, type) : as_float(base);
    const float scale = type == 1 ? 32000.f : type == 2 ? 65535.f : 255.f;
    auto check = [&](const auto& sampler) {
      std::uniform_real_distribution<float> u(0.f, 1.f);
      int interior = 0;
      for (int i = 0; i < 2000; ++i) {
        const glm::vec3 p(1.f + u(rng) * float(dims.x - 3), 1.f + u(rng) * float(dims.y - 3), 1.f + u(rng) * float(dims.z - 3));
        const SampleCell c = sampler.cells.locate(p);
        if (!sampler.interior(c)) continue;
        ++interior;
        const glm::vec3 a = sampler.gradient_in_cell(c), b = sampler.gradient_sampled(p);
        for (int axis = 0; axis < 3; ++axis) ASSERT_NEAR(a[axis], b[axis], 2e-6f * scale) << "type " << type << " axis " << axis;
      }
      EXPECT_GT(interior, 1900);
    };
    if (type == 0) check(VolumeSampler<std::uint8_t>(volume));
    if (type == 1) check(VolumeSampler<std::int16_t>(volume));
    if (type == 2) check(VolumeSampler<std::uint16_t>(volume));
    if (type == 3) check(VolumeSampler<float>(volume));
  }
}

TEST(ClassificationLut, IndexRoundsAndClampsToTheTable) {
  TransferFunction tf;
  tf.points = {{10.0, {0.f, 0.f, 0.f, 0.f}}, {20.0, {1.f, 1.f, 1.f, 1.f}}};
  const ClassificationLut lut(tf, 1.0, 11);  // entries at 10, 11, ..., 20
  EXPECT_EQ(lut.index(-1e30f), 0u);
  EXPECT_EQ(lut.index(9.f), 0u);
  EXPECT_EQ(lut.index(10.f), 0u);
  EXPECT_EQ(lut.index(10.49f), 0u);
  EXPECT_EQ(lut.index(10.51f), 1u);
  EXPECT_EQ(lut.index(15.f), 5u);
  EXPECT_EQ(lut.index(19.6f), 10u);
  EXPECT_EQ(lut.index(20.f), 10u);
  EXPECT_EQ(lut.index(1e30f), 10u);
}

// The pieces adaptive classification compares: one per control-point interval, consecutive
// transparent or faint ones (opacity per step below kFaintPieceOpacity) counted as one.
TEST(ClassificationLut, PiecesMergeTransparentAndFaintIntervals) {
  TransferFunction tf;
  tf.points = {{0.0, {0.f, 0.f, 0.f, 0.f}},  {10.0, {1.f, 0.f, 0.f, 0.f}},   {20.0, {1.f, 1.f, 1.f, 0.5f}},
               {30.0, {0.f, 0.f, 0.f, 0.f}}, {40.0, {0.f, 1.f, 0.f, 0.005f}}, {50.0, {0.f, 0.f, 1.f, 0.f}},
               {60.0, {1.f, 1.f, 1.f, 0.f}}};
  const ClassificationLut lut(tf, 1.0, 601);  // entries every 0.1
  auto piece = [&](float v) { return lut.piece[lut.index(v)]; };
  EXPECT_EQ(piece(-5.f), piece(5.f));     // below the table and 0..10: transparent
  EXPECT_NE(piece(5.f), piece(15.f));     // 10..20 rises to 0.5
  EXPECT_NE(piece(15.f), piece(25.f));    // a bend at 20
  EXPECT_NE(piece(25.f), piece(35.f));    // 30..40 is faint, 20..30 is not
  EXPECT_EQ(piece(35.f), piece(45.f));    // 30..60: at most 0.005 per step, faint
  EXPECT_EQ(piece(45.f), piece(55.f));
  EXPECT_EQ(piece(55.f), piece(70.f));    // and above the table
  // At a step of 10 mm the 30..60 stretch carries 1 - 0.995^10 = 4.9 % per step: no longer faint.
  const ClassificationLut coarse(tf, 10.0, 601);
  EXPECT_NE(coarse.piece[coarse.index(35.f)], coarse.piece[coarse.index(45.f)]);
  EXPECT_EQ(coarse.piece[coarse.index(5.f)], coarse.piece[coarse.index(-5.f)]);
}

// Adaptive classification's sub-samples: four entries composited front to back as samples of a
// quarter (or an eighth) of the step, against the definition in double: each sub-sample's
// opacity 1 - (1 - a)^(1/n), colour weighted by the transmittance in front of it. Transparent
// entries leave everything as it was; eight sub-samples of one entry give the step's opacity.
TEST(ClassificationLut, SubSamplesCompositeAsTheirDefinition) {
  TransferFunction tf;
  tf.points = {{0.0, {0.f, 0.f, 0.f, 0.f}}, {10.0, {1.f, 0.2f, 0.1f, 0.3f}}, {20.0, {0.1f, 1.f, 0.5f, 0.9f}},
               {30.0, {0.f, 0.f, 1.f, 0.f}}};
  const ClassificationLut lut(tf, 1.5, 301);
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::uint32_t> entry(0, 301);  // 301: the NaN entry
  std::uniform_real_distribution<float> u(0.f, 1.f);
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const bool eighth = n % 2 == 1;
    std::uint32_t index[4];
    for (auto& i : index) i = n % 5 == 0 ? 0u : entry(rng);
    const float t_in = u(rng);
    glm::vec3 rgb(u(rng), u(rng), u(rng));
    float t = t_in;
    const glm::vec3 rgb_in = rgb;
    lut.composite_sub4(index, eighth, rgb, t);
    glm::dvec3 want = glm::dvec3(rgb_in);
    double tw = t_in;
    for (const std::uint32_t i : index) {
      const glm::vec4& c = lut.rgba_step[i];
      const double a = 1.0 - std::pow(1.0 - double(c.a), eighth ? 0.125 : 0.25);
      want += tw * a * glm::dvec3(glm::vec3(c));
      tw *= 1.0 - a;
    }
    worst = std::max({worst, std::abs(double(t) - tw), std::abs(double(rgb.r) - want.r), std::abs(double(rgb.g) - want.g),
                      std::abs(double(rgb.b) - want.b)});
    if (n % 5 == 0) {
      EXPECT_EQ(t, t_in);
      EXPECT_EQ(rgb, rgb_in);
    }
  }
  EXPECT_LT(worst, 2e-6);
  const std::uint32_t same[4] = {150, 150, 150, 150};  // value 15: 0.6 per mm
  glm::vec3 rgb(0.f);
  float t = 1.f;
  lut.composite_sub4(same, true, rgb, t);
  lut.composite_sub4(same, true, rgb, t);
  EXPECT_NEAR(1.f - t, lut.rgba_step[150].a, 2e-6f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb[c], lut.rgba_step[150][c] * lut.rgba_step[150].a, 2e-6f);
}

}  // namespace
}  // namespace rvx
