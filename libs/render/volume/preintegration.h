#pragma once
// Pre-integrated classification (Engel, Kraus, Ertl 2001): a segment of the ray is classified
// from the values at its two ends (front, back) and its length, as the exact integral of the
// classification along it with the value varying linearly between the ends, instead of from one
// point sample. Thin shells and narrow table bands that a point sample steps over are caught
// whenever their values lie between the segment's ends.
//
// The table: the classification sampled at `size` knots over its control-point range (the grid
// of ClassificationLut, so both see the same transparent ranges), extinction tau = -ln(1 - a) /
// unit (a: opacity per unit distance) and colour linear between knots and constant beyond the
// end knots. Along a segment of length L with ends vf, vb:
//   opacity   alpha = 1 - exp(-L tau_mean),      tau_mean = (T(vb) - T(vf)) / (vb - vf)
//   colour    rgb   = (K(vb) - K(vf)) / (T(vb) - T(vf))   (extinction-weighted mean colour)
// with T = integral of tau and K = integral of rgb * tau over the value, both exact for the
// piecewise-linear table (quadratic and cubic in each knot cell). The 2D (front, back) table of
// the paper is never stored: each entry is computed from these 1D integrals when needed (a
// 4,096^2 table would be 256 MB; a coarser one would quantise the pairs), which also makes the
// length exact: the opacity of any length comes from the same mean extinction, so a segment
// split at a surface hit into parts (front, v_hit, l1) and (v_hit, back, l2), v_hit on the line
// between the ends, has (1 - alpha1)(1 - alpha2) = 1 - alpha exactly, and a full segment obeys
// opacity correction 1 - (1 - alpha_s)^(L/s) exactly.
//
// The colour neglects self-attenuation inside one segment (Engel et al.'s 1D-integral form),
// normalised by the exact opacity so it never exceeds it: exact where the colour is constant
// across the segment's value range (a band, a shell), and off by at most alpha/2 of the colour
// change across it otherwise.
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/classification.h"
#include "scene/label_volume.h"

namespace rvx {

// Where a value falls in the table: knot cell (0: below the first knot, size: above the last)
// and the position in it in knot spacings (0..1 inside the knot range, unbounded in the two
// outer cells).
struct TablePoint {
  std::uint32_t cell;
  float x;
};

class PreIntegrationTable {
 public:
  PreIntegrationTable() = default;
  // Same knots as ClassificationLut(tf, step, size).
  explicit PreIntegrationTable(const TransferFunction& tf, int size = 4096);

  [[gnu::always_inline]] TablePoint locate(float value) const {
    float f = (value - lo_) * scale_;
    // Far values (and infinities) are held at +-2^40 knot spacings, where the outer cells'
    // constant classification is all that matters; NaN compares false and reads as far below.
    f = f > -kFar ? (f < kFar ? f : kFar) : -kFar;
    const float c = std::floor(f);
    // Cells 1..size-1 are the knot intervals, 0 and size the constant ends; cell i starts at
    // knot i - 1.
    const float cell = c >= 0.f ? (c < last_knot_ ? c + 1.f : last_cell_) : 0.f;
    return {std::uint32_t(cell), f - (cell - 1.f)};
  }

  // Colour (not premultiplied) and opacity of a segment of `length_mm` whose value runs linearly
  // from `front` to `back`. Opacity exactly 0 when the table is transparent over the range.
  glm::vec4 segment(TablePoint front, TablePoint back, float length_mm) const;
  glm::vec4 segment(float front, float back, float length_mm) const {
    return segment(locate(front), locate(back), length_mm);
  }
  // The table at one value: colour and extinction per mm (the limit of a segment with equal ends).
  glm::vec4 color_extinction(float value) const;

  // True when the table is transparent over every value in [vlo, vhi] (all knots whose cells
  // touch the range have opacity 0), so any segment with both ends in the range adds nothing.
  bool transparent(float vlo, float vhi) const;
  int size() const { return size_; }

 private:
  struct Cell {
    double t0;        // T at the cell's left end
    double k0[3];     // K at the cell's left end
    float tau, dtau;  // extinction at the left end and its change over the cell, per mm
    // rgb * tau over the cell: a + b x + c x^2 per channel
    float a[3], b[3], c[3];
  };
  double integral_t(const Cell& c, double x) const;
  glm::dvec3 integral_k(const Cell& c, double x) const;

  static constexpr float kFar = 1099511627776.f;  // 2^40
  float lo_ = 0.f, scale_ = 0.f;
  float last_knot_ = 0.f;  // size - 1
  float last_cell_ = 0.f;  // size
  double h_ = 1.0;         // knot spacing in value units
  int size_ = 0;
  std::vector<Cell> cells_;              // size + 1
  std::vector<std::uint32_t> opaque_before_;  // knots before i with extinction > 0
};

// Extinction per mm of an opacity `a` per `unit_mm`; opacities near 1 are capped at a
// transmittance of 1e-6 per unit (invisible behind it), keeping the integrals finite.
double extinction_per_mm(double a, double unit_mm);

// Per-label tables of a segmented volume (see label_classifier.h): a label with its own table
// gets its own pre-integration, "scene" labels the scene's, and a constant label its colour
// and extinction (whose segment opacity 1 - exp(-tau L) is the corrected opacity).
struct LabelPreClass {
  const PreIntegrationTable* table = nullptr;  // null: constant
  glm::vec3 rgb{0.f};
  float extinction_per_mm = 0.f;  // 0 when hidden
};

struct LabelPreIntegration {
  std::vector<PreIntegrationTable> own;  // addresses stay put (reserved)
  std::vector<LabelPreClass> classes;    // by label value; values past the end are hidden

  // Colour and opacity of a segment of one label whose intensity runs from front to back.
  glm::vec4 segment(Label l, TablePoint front, TablePoint back, float length_mm) const {
    if (l >= classes.size()) return glm::vec4(0.f);
    const LabelPreClass& c = classes[l];
    if (c.table) return c.table->segment(front, back, length_mm);
    if (!(c.extinction_per_mm > 0.f)) return glm::vec4(0.f);
    return glm::vec4(c.rgb, -std::expm1(-c.extinction_per_mm * length_mm));
  }
};

// `scene_table` must outlive the result.
LabelPreIntegration make_label_preintegration(const LabelTable& table, const PreIntegrationTable& scene_table);

// The tables of the last classification, rebuilt only when it changes (compared by value: the
// control points, units, and for labels every label's entry). Kept in the FrameCache.
class PreIntegrationCache {
 public:
  const PreIntegrationTable& table(const TransferFunction& tf);
  // After table() for the scene's function.
  const LabelPreIntegration& labels(const LabelTable& labels);
  int table_builds = 0, label_builds = 0;

 private:
  TransferFunction tf_;
  bool have_table_ = false;
  PreIntegrationTable table_;
  LabelTable label_table_;
  bool have_labels_ = false;
  int labels_for_build_ = -1;  // table_builds when the labels were made (they point at table_)
  LabelPreIntegration labels_;
};

}  // namespace rvx
