#pragma once
// Lighting of volume samples (gradient normals) and mesh faces (face normals).
//   PhongParams  the headlight Phong model, one sample at a time;
//   PhongLanes   the same for four volume samples at once (SSE2, one lane per sample doing
//                exactly PhongParams' and lit_by's arithmetic: the same bits). Where the target
//                has no SSE2, `available` is false and the compositor lights one sample at a time.
#include <cmath>

#include <glm/glm.hpp>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rvx {

// x^n by squaring (n's bits from the lowest): the highlight's power in a few multiplies instead
// of a powf call per lit sample, and with the same bits in four lanes (PhongLanes). Within a few
// float ulps of std::pow for x in [0, 1] (docs/measurements.md).
[[gnu::always_inline]] inline float whole_power(float x, int n) {
  float r = 1.f;
  for (float b = x; n > 0; n >>= 1, b *= b)
    if (n & 1) r *= b;
  return r;
}

// Headlight Phong (light at the eye, so the half vector is the view direction); two-sided.
struct PhongParams {
  float ambient = 0.3f, diffuse = 0.7f, specular = 0.25f;
  int shininess = 24;  // a whole exponent (whole_power)
  glm::vec3 shade(const glm::vec3& rgb, float n_dot_v) const {
    const float d = std::abs(n_dot_v);
    return glm::min(rgb * (ambient + diffuse * d) + glm::vec3(specular * whole_power(d, shininess)),
                    glm::vec3(1.f));
  }
};

// A volume sample's colour lit by its gradient (index space), as the compositor lights every
// sample: the gradient taken to world space, and where it has a length (> 1e-6) the colour shaded
// with the normal's cosine to the ray. The reference PhongLanes is tested against.
[[gnu::always_inline]] inline glm::vec4 lit_by_gradient(const PhongParams& phong, const glm::mat3& gradient_to_world,
                                                        const glm::vec3& dir_world, const glm::vec3& gradient,
                                                        glm::vec4 c) {
  const glm::vec3 g = gradient_to_world * gradient;
  const float g_len = glm::length(g);
  if (g_len > 1e-6f) c = glm::vec4(phong.shade(glm::vec3(c), glm::dot(g, dir_world) / g_len), c.a);
  return c;
}

#if defined(__SSE2__)
// lit_by_gradient of four samples, one per lane, for those with opacity > 0 (the others are left
// as they are, as the compositor leaves transparent samples unlit). Every operation is the scalar
// one's in the same order (glm's mat3 * vec3, dot and length are left to right; min(x, 1) picks x
// for NaN like glm::min), so each lane has the scalar result's bits.
struct PhongLanes {
  static constexpr bool available = true;
  __m128 m[9];  // gradient_to_world[col][row] broadcast, at m[3 col + row]
  __m128 ambient, diffuse, specular;
  int shininess;

  PhongLanes(const PhongParams& phong, const glm::mat3& gradient_to_world)
      : ambient(_mm_set1_ps(phong.ambient)), diffuse(_mm_set1_ps(phong.diffuse)),
        specular(_mm_set1_ps(phong.specular)), shininess(phong.shininess) {
    for (int col = 0; col < 3; ++col)
      for (int row = 0; row < 3; ++row) m[3 * col + row] = _mm_set1_ps(gradient_to_world[col][row]);
  }

  // The four gradients in lanes (gx, gy, gz: index space).
  [[gnu::always_inline]] void light(__m128 gx, __m128 gy, __m128 gz, const glm::vec3& dir_world, glm::vec4 c[4]) const {
    auto row = [&](int r) __attribute__((always_inline)) {
      return _mm_add_ps(_mm_add_ps(_mm_mul_ps(m[r], gx), _mm_mul_ps(m[3 + r], gy)), _mm_mul_ps(m[6 + r], gz));
    };
    const __m128 wx = row(0), wy = row(1), wz = row(2);
    const __m128 len =
        _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(wx, wx), _mm_mul_ps(wy, wy)), _mm_mul_ps(wz, wz)));
    const __m128 dot = _mm_add_ps(_mm_add_ps(_mm_mul_ps(wx, _mm_set1_ps(dir_world.x)), _mm_mul_ps(wy, _mm_set1_ps(dir_world.y))),
                                  _mm_mul_ps(wz, _mm_set1_ps(dir_world.z)));
    const __m128 d = _mm_andnot_ps(_mm_set1_ps(-0.f), _mm_div_ps(dot, len));
    __m128 power = _mm_set1_ps(1.f);
    __m128 b = d;
    for (int n = shininess; n > 0; n >>= 1, b = _mm_mul_ps(b, b))
      if (n & 1) power = _mm_mul_ps(power, b);
    const __m128 k = _mm_add_ps(ambient, _mm_mul_ps(diffuse, d));
    const __m128 highlight = _mm_mul_ps(specular, power);
    __m128 r = _mm_loadu_ps(&c[0].r), g = _mm_loadu_ps(&c[1].r), bl = _mm_loadu_ps(&c[2].r), a = _mm_loadu_ps(&c[3].r);
    _MM_TRANSPOSE4_PS(r, g, bl, a);
    const __m128 lit = _mm_and_ps(_mm_cmpgt_ps(len, _mm_set1_ps(1e-6f)), _mm_cmpgt_ps(a, _mm_setzero_ps()));
    const __m128 one = _mm_set1_ps(1.f);
    auto channel = [&](__m128 x) __attribute__((always_inline)) {
      const __m128 shaded = _mm_min_ps(one, _mm_add_ps(_mm_mul_ps(x, k), highlight));
      return _mm_or_ps(_mm_and_ps(lit, shaded), _mm_andnot_ps(lit, x));
    };
    r = channel(r);
    g = channel(g);
    bl = channel(bl);
    _MM_TRANSPOSE4_PS(r, g, bl, a);
    _mm_storeu_ps(&c[0].r, r);
    _mm_storeu_ps(&c[1].r, g);
    _mm_storeu_ps(&c[2].r, bl);
    _mm_storeu_ps(&c[3].r, a);
  }
  // The same with the gradients one per sample (those of transparent samples are not read).
  [[gnu::always_inline]] void light(const glm::vec3 gradient[4], const glm::vec3& dir_world, glm::vec4 c[4]) const {
    auto lanes = [&](int axis) __attribute__((always_inline)) {
      return _mm_setr_ps(gradient[0][axis], gradient[1][axis], gradient[2][axis], gradient[3][axis]);
    };
    light(lanes(0), lanes(1), lanes(2), dir_world, c);
  }
};
#else
struct PhongLanes {
  static constexpr bool available = false;
  PhongLanes(const PhongParams&, const glm::mat3&) {}
  void light(const glm::vec3[4], const glm::vec3&, glm::vec4[4]) const {}
};
#endif

}  // namespace rvx
