#include "scene/volume_bricks.h"

#include <chrono>
#include <cstring>
#include <limits>
#include <type_traits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rvx {
namespace {

// One lane of T for the folds below: std::min / std::max semantics, the new value second (for
// float: a NaN voxel leaves the bound as it was).
template <class T>
struct ScalarLanes {
  using V = T;
  static constexpr std::size_t n = 1;
  static V splat(T x) { return x; }
  static V load(const T* p) { return *p; }
  static void store(T* p, V v) { *p = v; }
  static V min(V acc, V v) { return std::min(acc, v); }
  static V max(V acc, V v) { return std::max(acc, v); }
};

#if defined(__SSE2__)
// 16 bytes of T. Each lane keeps ScalarLanes' semantics (_mm_min_ps(v, acc) is v < acc ? v : acc).
template <class T>
struct Lanes;
template <>
struct Lanes<float> {
  using V = __m128;
  static constexpr std::size_t n = 4;
  static V splat(float x) { return _mm_set1_ps(x); }
  static V load(const float* p) { return _mm_loadu_ps(p); }
  static void store(float* p, V v) { _mm_storeu_ps(p, v); }
  static V min(V acc, V v) { return _mm_min_ps(v, acc); }
  static V max(V acc, V v) { return _mm_max_ps(v, acc); }
};
template <class T>
struct IntLanes {
  using V = __m128i;
  static constexpr std::size_t n = 16 / sizeof(T);
  static V raw(const T* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
  static void raw_store(T* p, V v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
};
template <>
struct Lanes<std::uint8_t> : IntLanes<std::uint8_t> {
  static V splat(std::uint8_t x) { return _mm_set1_epi8(char(x)); }
  static V load(const std::uint8_t* p) { return raw(p); }
  static void store(std::uint8_t* p, V v) { raw_store(p, v); }
  static V min(V acc, V v) { return _mm_min_epu8(acc, v); }
  static V max(V acc, V v) { return _mm_max_epu8(acc, v); }
};
template <>
struct Lanes<std::int16_t> : IntLanes<std::int16_t> {
  static V splat(std::int16_t x) { return _mm_set1_epi16(x); }
  static V load(const std::int16_t* p) { return raw(p); }
  static void store(std::int16_t* p, V v) { raw_store(p, v); }
  static V min(V acc, V v) { return _mm_min_epi16(acc, v); }
  static V max(V acc, V v) { return _mm_max_epi16(acc, v); }
};
// uint16 is folded as int16 with the sign bit flipped (SSE2 has no unsigned 16-bit min/max):
// flipped on loading, flipped back on storing.
template <>
struct Lanes<std::uint16_t> : IntLanes<std::uint16_t> {
  static V flip() { return _mm_set1_epi16(std::int16_t(0x8000)); }
  static V splat(std::uint16_t x) { return _mm_set1_epi16(std::int16_t(std::uint16_t(x ^ 0x8000u))); }
  static V load(const std::uint16_t* p) { return _mm_xor_si128(raw(p), flip()); }
  static void store(std::uint16_t* p, V v) { raw_store(p, _mm_xor_si128(v, flip())); }
  static V min(V acc, V v) { return _mm_min_epi16(acc, v); }
  static V max(V acc, V v) { return _mm_max_epi16(acc, v); }
};
#else
template <class T>
struct Lanes : ScalarLanes<T> {};
#endif

// lo[x] = the least of rows[r][x] over r (and of numeric_limits::max()), hi[x] the greatest (and
// of lowest()), for x < n. 64 bytes of each row at a time, held in registers across all rows:
// one load, min and max per 16 bytes of voxels, and lo/hi written once.
// The fold reads 25 rows side by side, more streams than the hardware prefetcher follows: each
// row's line 256 bytes ahead is asked for explicitly (one core, 512x512x140 int16 CT: 10.5 ->
// 8.8 ms; 128 bytes: 9.6, 1,024: 11.5; docs/measurements.md).
constexpr std::size_t kPrefetchBytes = 256;

template <class T>
void fold_rows(const T* const* rows, int nrows, std::size_t n, T* lo, T* hi) {
  using L = Lanes<T>;
  using V = typename L::V;
  constexpr T top = std::numeric_limits<T>::max(), bottom = std::numeric_limits<T>::lowest();
  std::size_t x = 0;
  for (; x + 4 * L::n <= n; x += 4 * L::n) {
    V l0 = L::splat(top), l1 = l0, l2 = l0, l3 = l0;
    V h0 = L::splat(bottom), h1 = h0, h2 = h0, h3 = h0;
    for (int r = 0; r < nrows; ++r) {
      const T* p = rows[r] + x;
      // (an address, not a pointer into the row: past the last voxel it points nowhere)
      __builtin_prefetch(reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(p) + kPrefetchBytes));
      const V v0 = L::load(p), v1 = L::load(p + L::n), v2 = L::load(p + 2 * L::n), v3 = L::load(p + 3 * L::n);
      l0 = L::min(l0, v0), l1 = L::min(l1, v1), l2 = L::min(l2, v2), l3 = L::min(l3, v3);
      h0 = L::max(h0, v0), h1 = L::max(h1, v1), h2 = L::max(h2, v2), h3 = L::max(h3, v3);
    }
    L::store(lo + x, l0), L::store(lo + x + L::n, l1), L::store(lo + x + 2 * L::n, l2), L::store(lo + x + 3 * L::n, l3);
    L::store(hi + x, h0), L::store(hi + x + L::n, h1), L::store(hi + x + 2 * L::n, h2), L::store(hi + x + 3 * L::n, h3);
  }
  for (; x + L::n <= n; x += L::n) {
    V l = L::splat(top), h = L::splat(bottom);
    for (int r = 0; r < nrows; ++r) {
      const V v = L::load(rows[r] + x);
      l = L::min(l, v), h = L::max(h, v);
    }
    L::store(lo + x, l), L::store(hi + x, h);
  }
  using S = ScalarLanes<T>;
  for (; x < n; ++x) {
    T l = top, h = bottom;
    for (int r = 0; r < nrows; ++r) l = S::min(l, rows[r][x]), h = S::max(h, rows[r][x]);
    lo[x] = l, hi[x] = h;
  }
}

template <class T>
void range_slab(const T* voxels, const glm::ivec3& n, const glm::ivec3& count, int bz, T* col_lo, T* col_hi, T* lo,
                T* hi) {
  for (int by = 0; by < count.y; ++by) {
    const std::size_t out = (std::size_t(bz) * std::size_t(count.y) + std::size_t(by)) * std::size_t(count.x);
    brick_row_ranges(voxels, n, count, bz, by, col_lo, col_hi, lo + out, hi + out);
  }
}

}  // namespace

template <class T>
void brick_row_ranges(const T* voxels, const glm::ivec3& n, const glm::ivec3& count, int bz, int by, T* col_lo,
                      T* col_hi, T* lo_out, T* hi_out) {
  const std::size_t nx = std::size_t(n.x);
  const T* rows[(kBrickCells + 1) * (kBrickCells + 1)];
  int k0, k1, j0, j1;
  brick_voxel_range(bz, n.z, k0, k1);
  brick_voxel_range(by, n.y, j0, j1);
  int nrows = 0;
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j) rows[nrows++] = voxels + (std::size_t(k) * std::size_t(n.y) + std::size_t(j)) * nx;
  fold_rows(rows, nrows, nx, col_lo, col_hi);
  // Bricks whose 5 columns all lie inside the row, unrolled; then the last, clipped ones.
  const int whole = std::min(count.x, (n.x - 1) / kBrickCells);
  for (int bx = 0; bx < whole; ++bx) {
    const T* l = col_lo + std::size_t(bx) * kBrickCells;
    const T* h = col_hi + std::size_t(bx) * kBrickCells;
    static_assert(kBrickCells == 4);
    lo_out[bx] = std::min(std::min(std::min(l[0], l[1]), std::min(l[2], l[3])), l[4]);
    hi_out[bx] = std::max(std::max(std::max(h[0], h[1]), std::max(h[2], h[3])), h[4]);
  }
  for (int bx = whole; bx < count.x; ++bx) {
    int i0, i1;
    brick_voxel_range(bx, n.x, i0, i1);
    T a = col_lo[std::size_t(i0)], b = col_hi[std::size_t(i0)];
    for (int i = i0 + 1; i <= i1; ++i) {
      a = std::min(a, col_lo[std::size_t(i)]);
      b = std::max(b, col_hi[std::size_t(i)]);
    }
    lo_out[bx] = a;
    hi_out[bx] = b;
  }
}

namespace {

// voxel_fingerprint of a VoxelStorage holding `values` (its alternative `type_index`).
template <class T>
std::uint64_t fingerprint_of(std::size_t type_index, const std::vector<T>& values) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t x) { h = (h ^ x) * 1099511628211ull; };
  mix(type_index);
  const std::size_t n = values.size();
  mix(n);
  mix(sizeof(T));
  const std::size_t count = std::min<std::size_t>(n, 4096);
  for (std::size_t i = 0; i < count; ++i) {
    const T v = values[i * n / count];
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof(T));
    mix(bits);
  }
  return h;
}

// The alternative of VoxelStorage that holds std::vector<T>.
template <class T, std::size_t I = 0>
constexpr std::size_t storage_index() {
  if constexpr (std::is_same_v<std::variant_alternative_t<I, VoxelStorage>, std::vector<T>>) return I;
  else return storage_index<T, I + 1>();
}

}  // namespace

std::uint64_t voxel_fingerprint(const VoxelStorage& voxels) {
  return std::visit([&](const auto& values) { return fingerprint_of(voxels.index(), values); }, voxels);
}

bool VolumeBricks::describe(const Volume& volume, std::uint64_t fingerprint_of_volume) const {
  const void* data = std::visit([](const auto& v) -> const void* { return v.data(); }, volume.voxels);
  return data == voxels && dims == volume.geometry.dims && lo.index() == volume.voxels.index() &&
         fingerprint == fingerprint_of_volume && volume.geometry.voxel_count() > 0;
}

bool VolumeBricks::describe(const Volume& volume) const {
  const void* data = std::visit([](const auto& v) -> const void* { return v.data(); }, volume.voxels);
  return data == voxels && describe(volume, voxel_fingerprint(volume.voxels));
}

template <class T>
VolumeBricksBuilder<T>::VolumeBricksBuilder(const glm::ivec3& dims)
    : dims_(dims), count_(brick_count(dims)),
      lo_(std::size_t(count_.x) * std::size_t(count_.y) * std::size_t(count_.z)), hi_(lo_.size()),
      col_lo_(std::size_t(dims.x)), col_hi_(std::size_t(dims.x)) {}

template <class T>
void VolumeBricksBuilder<T>::read_up_to(const T* voxels, std::size_t filled) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t slice = std::size_t(dims_.x) * std::size_t(dims_.y);
  for (; next_slab_ < count_.z; ++next_slab_) {
    int k0, k1;
    brick_voxel_range(next_slab_, dims_.z, k0, k1);
    if (filled < (std::size_t(k1) + 1) * slice) break;
    range_slab(voxels, dims_, count_, next_slab_, col_lo_.data(), col_hi_.data(), lo_.data(), hi_.data());
  }
  ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

template <class T>
VolumeBricks VolumeBricksBuilder<T>::finish(const std::vector<T>& voxels) {
  read_up_to(voxels.data(), voxels.size());
  const auto start = std::chrono::steady_clock::now();
  VolumeBricks b;
  b.dims = dims_;
  b.count = count_;
  b.lo = std::move(lo_);
  b.hi = std::move(hi_);
  b.voxels = voxels.data();
  // The fingerprint of the storage the volume will hold (these voxels, moved into it).
  b.fingerprint = fingerprint_of(storage_index<T>(), voxels);
  ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  b.build_ms = ms_;
  return b;
}

VolumeBricks build_volume_bricks(const Volume& volume) {
  return std::visit(
      [&](const auto& voxels) {
        using T = typename std::decay_t<decltype(voxels)>::value_type;
        VolumeBricksBuilder<T> builder(volume.geometry.dims);
        return builder.finish(voxels);
      },
      volume.voxels);
}

#define RVX_BRICK_TYPE(T)                                                                                      \
  template void brick_row_ranges<T>(const T*, const glm::ivec3&, const glm::ivec3&, int, int, T*, T*, T*, T*); \
  template class VolumeBricksBuilder<T>;
RVX_BRICK_TYPE(std::uint8_t)
RVX_BRICK_TYPE(std::int16_t)
RVX_BRICK_TYPE(std::uint16_t)
RVX_BRICK_TYPE(float)
#undef RVX_BRICK_TYPE

}  // namespace rvx
