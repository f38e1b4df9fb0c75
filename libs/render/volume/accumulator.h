#pragma once
// A ray's colour and opacity, accumulated front to back (premultiplied colour):
//   RayAccumulator  the ray's running sum between the compositor's steps;
//   RunAccumulator  the same sum held in registers through a run of samples (SSE2: the colour
//                   in one vector, the opacity broadcast in another, so a sample's weight takes
//                   one shuffle; elsewhere plain floats). Both do exactly the same arithmetic.
#include <glm/glm.hpp>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rvx {

struct RayAccumulator {
  glm::vec3 color{0.f};  // premultiplied
  float alpha = 0.f;
  void add(const glm::vec3& rgb, float a) {
    const float w = (1.f - alpha) * a;
    color += w * rgb;
    alpha += w;
  }
};

#if defined(__SSE2__)
class RunAccumulator {
 public:
  [[gnu::always_inline]] explicit RunAccumulator(const RayAccumulator& a)
      : color_(_mm_setr_ps(a.color.r, a.color.g, a.color.b, 0.f)), alpha_(_mm_set1_ps(a.alpha)) {}

  // RayAccumulator::add of (rgb, a) term for term; true once the opacity reaches `stop_at`.
  [[gnu::always_inline]] bool add(const glm::vec4& rgba, float stop_at) {
    const __m128 c = _mm_loadu_ps(&rgba.r);
    const __m128 w = _mm_mul_ps(_mm_sub_ps(_mm_set1_ps(1.f), alpha_), _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3)));
    color_ = _mm_add_ps(color_, _mm_mul_ps(w, c));
    alpha_ = _mm_add_ps(alpha_, w);
    return !(_mm_cvtss_f32(alpha_) < stop_at);
  }

  // add() without the test, for a group of samples tested once after it: with opacities in
  // [0, 1] the accumulated opacity never falls below 1 once it has reached it, and never falls at
  // all below 1, so it reached a `stop_at` <= 1 inside the group only if it has at the end (and a
  // NaN stays NaN).
  [[gnu::always_inline]] void accumulate(const glm::vec4& rgba) {
    const __m128 c = _mm_loadu_ps(&rgba.r);
    const __m128 w = _mm_mul_ps(_mm_sub_ps(_mm_set1_ps(1.f), alpha_), _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3)));
    color_ = _mm_add_ps(color_, _mm_mul_ps(w, c));
    alpha_ = _mm_add_ps(alpha_, w);
  }
  [[gnu::always_inline]] bool reached(float stop_at) const { return !(_mm_cvtss_f32(alpha_) < stop_at); }

  [[gnu::always_inline]] RayAccumulator result() const {
    alignas(16) float lanes[4];
    _mm_store_ps(lanes, color_);
    return {{lanes[0], lanes[1], lanes[2]}, _mm_cvtss_f32(alpha_)};
  }

 private:
  __m128 color_;  // lane 3 unused
  __m128 alpha_;  // the opacity in every lane
};
#else
class RunAccumulator {
 public:
  explicit RunAccumulator(const RayAccumulator& a) : acc_(a) {}
  bool add(const glm::vec4& rgba, float stop_at) {
    acc_.add(glm::vec3(rgba), rgba.a);
    return !(acc_.alpha < stop_at);
  }
  void accumulate(const glm::vec4& rgba) { acc_.add(glm::vec3(rgba), rgba.a); }
  bool reached(float stop_at) const { return !(acc_.alpha < stop_at); }
  RayAccumulator result() const { return acc_; }

 private:
  RayAccumulator acc_;
};
#endif

}  // namespace rvx
