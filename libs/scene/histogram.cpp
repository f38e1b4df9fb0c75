#include "scene/histogram.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

namespace rvx {

double Histogram::bin_width() const {
  return counts.empty() ? 1.0 : std::max(hi - lo, 1e-12) / double(counts.size());
}

std::size_t Histogram::bin_of(double value) const {
  if (counts.empty()) return 0;
  const double f = (value - lo) / bin_width();
  if (!(f > 0.0)) return 0;
  return std::min(counts.size() - 1, std::size_t(f));
}

std::uint64_t Histogram::total(std::size_t first_bin) const {
  std::uint64_t n = 0;
  for (std::size_t i = first_bin; i < counts.size(); ++i) n += counts[i];
  return n;
}

double Histogram::percentile(double fraction, std::size_t first_bin) const {
  const std::uint64_t n = total(first_bin);
  if (n == 0) return first_bin < counts.size() ? bin_start(first_bin) : hi;
  const double target = std::clamp(fraction, 0.0, 1.0) * double(n);
  double below = 0.0;
  for (std::size_t i = first_bin; i < counts.size(); ++i) {
    const double c = double(counts[i]);
    if (c > 0.0 && below + c >= target) return bin_start(i) + bin_width() * (target - below) / c;
    below += c;
  }
  return hi;
}

Histogram volume_histogram(const Volume& volume, int bins) {
  Histogram h;
  // Plain locals, not a structured binding: clang before 16 cannot capture bindings in lambdas
  // (the sanitizer stage builds with Debian 12's clang 14).
  const auto range = volume.value_range();
  const double lo = range.first, hi = range.second;
  h.lo = lo;
  h.hi = hi;
  bins = std::max(bins, 1);
  std::visit(
      [&](const auto& voxels) {
        using T = typename std::decay_t<decltype(voxels)>::value_type;
        if constexpr (std::is_integral_v<T>) {
          // One bin per value when they are few; bin edges then sit half way between values.
          if (hi - lo + 1.0 <= double(bins)) {
            bins = int(hi - lo) + 1;
            h.lo = lo - 0.5;
            h.hi = hi + 0.5;
          }
        }
        h.counts.assign(std::size_t(bins), 0);
        const double scale = double(bins) / std::max(h.hi - h.lo, 1e-12);
        const double offset = h.lo;
        const std::size_t last = std::size_t(bins) - 1;
        for (const T v : voxels) {
          if constexpr (std::is_floating_point_v<T>)
            if (!std::isfinite(v)) continue;
          const double f = (double(v) - offset) * scale;
          ++h.counts[f > 0.0 ? std::min(last, std::size_t(f)) : 0];
        }
      },
      volume.voxels);
  return h;
}

std::size_t otsu_threshold_bin(const Histogram& h) {
  const std::size_t n = h.counts.size();
  if (n < 2) return 0;
  double total = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    total += double(h.counts[i]);
    sum += double(i) * double(h.counts[i]);
  }
  if (total == 0.0) return 0;
  double w0 = 0.0, sum0 = 0.0, best = -1.0;
  std::size_t best_bin = 1;
  for (std::size_t t = 1; t < n; ++t) {  // lower class: bins < t
    w0 += double(h.counts[t - 1]);
    sum0 += double(t - 1) * double(h.counts[t - 1]);
    const double w1 = total - w0;
    if (w0 == 0.0 || w1 == 0.0) continue;
    const double m0 = sum0 / w0, m1 = (sum - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      best_bin = t;
    }
  }
  return best_bin;
}

}  // namespace rvx
