#pragma once
// The distribution of a volume's values: what the classification editor draws under its curve and
// what the automatic table reads when the values have no absolute unit (MR).
#include <cstdint>
#include <vector>

#include "scene/volume.h"

namespace rvx {

struct Histogram {
  double lo = 0.0, hi = 0.0;          // value range covered: bin i holds [lo + i w, lo + (i+1) w)
  std::vector<std::uint64_t> counts;  // the last bin includes `hi`

  double bin_width() const;
  double bin_start(std::size_t bin) const { return lo + double(bin) * bin_width(); }
  std::size_t bin_of(double value) const;
  std::uint64_t total(std::size_t first_bin = 0) const;
  // The value below which `fraction` (0..1) of the counts in bins >= first_bin lie, linear
  // within the bin that crosses it.
  double percentile(double fraction, std::size_t first_bin = 0) const;
};

// Over the volume's value range. Integer volumes whose range is narrower than `bins` get one
// bin per integer value, so that no bin straddles two values.
Histogram volume_histogram(const Volume& volume, int bins = 256);

// Otsu's threshold: the first bin of the upper class that maximises the between-class variance.
// On an MR or CT head it separates the background (air, noise) from the tissue.
std::size_t otsu_threshold_bin(const Histogram& histogram);

}  // namespace rvx
