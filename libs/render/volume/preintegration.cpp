#include "render/volume/preintegration.h"

#include <algorithm>

namespace rvx {

double extinction_per_mm(double a, double unit_mm) {
  if (!(a > 0.0)) return 0.0;
  constexpr double kMinTransmittance = 1e-6;
  if (1.0 - a < kMinTransmittance) return -std::log(kMinTransmittance) / unit_mm;
  return -std::log1p(-a) / unit_mm;
}

PreIntegrationTable::PreIntegrationTable(const TransferFunction& tf, int size) {
  size = std::max(size, 2);
  size_ = size;
  const double first = tf.points.empty() ? 0.0 : tf.points.front().value;
  const double last = tf.points.empty() ? 1.0 : tf.points.back().value;
  const double span = std::max(last - first, 1e-9);
  lo_ = float(first);
  scale_ = float((size - 1) / span);
  last_knot_ = float(size - 1);
  last_cell_ = float(size);
  const double unit = tf.opacity_unit_distance_mm > 0.0 ? tf.opacity_unit_distance_mm : 1.0;

  std::vector<double> tau(static_cast<std::size_t>(size));
  std::vector<glm::dvec3> rgb(static_cast<std::size_t>(size));
  opaque_before_.assign(std::size_t(size) + 1, 0);
  for (int i = 0; i < size; ++i) {
    const glm::vec4 c = tf.evaluate(first + span * i / (size - 1));
    tau[std::size_t(i)] = extinction_per_mm(double(c.a), unit);
    rgb[std::size_t(i)] = glm::dvec3(glm::vec3(c));
    opaque_before_[std::size_t(i) + 1] = opaque_before_[std::size_t(i)] + (c.a > 0.f);
  }

  // Cell i spans knots i - 1 .. i; the two outer cells hold their end knot's values. Lanes:
  // extinction tau(x) = tau0 + dtau x, and rgb(x) tau(x) = c0 tau0 + (c0 dtau + dc tau0) x +
  // dc dtau x^2 per channel.
  cells_.resize(std::size_t(size) + 1);
  auto fill = [](Cell& cell, double tau0, double tau1, const glm::dvec3& c0, const glm::dvec3& c1) {
    const double dtau = tau1 - tau0;
    cell.a[0] = float(tau0);
    cell.b[0] = float(dtau);
    cell.c[0] = 0.f;
    for (int ch = 0; ch < 3; ++ch) {
      const double dc = c1[ch] - c0[ch];
      cell.a[ch + 1] = float(c0[ch] * tau0);
      cell.b[ch + 1] = float(c0[ch] * dtau + dc * tau0);
      cell.c[ch + 1] = float(dc * dtau);
    }
    for (int l = 0; l < 4; ++l) {
      cell.b2[l] = cell.b[l] * 0.5f;
      cell.c3[l] = cell.c[l] * (1.f / 3.f);
    }
  };
  // The integral over a whole cell (x = 0..1), from the float coefficients the lookups use, so
  // the running integral continues exactly what the cells' own polynomials give.
  auto whole = [](const Cell& c, int l) { return double(c.a[l]) + double(c.b2[l]) + double(c.c3[l]); };
  // Cell 0 ends at knot 0 where the running integrals are 0: it starts one spacing before.
  fill(cells_[0], tau[0], tau[0], rgb[0], rgb[0]);
  for (int l = 0; l < 4; ++l) cells_[0].p[l] = -whole(cells_[0], l);
  double run[4] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 1; i <= size; ++i) {
    Cell& c = cells_[std::size_t(i)];
    if (i < size) fill(c, tau[std::size_t(i - 1)], tau[std::size_t(i)], rgb[std::size_t(i - 1)], rgb[std::size_t(i)]);
    else fill(c, tau.back(), tau.back(), rgb.back(), rgb.back());
    for (int l = 0; l < 4; ++l) {
      c.p[l] = run[l];
      run[l] += whole(c, l);
    }
  }
}

glm::vec4 PreIntegrationTable::color_extinction(float value) const {
  const TablePoint p = locate(value);
  const Cell& c = cells_[p.cell];
  float g[4];
  for (int l = 0; l < 4; ++l) g[l] = c.a[l] + c.b[l] * p.x + c.c[l] * p.x * p.x;
  if (!(g[0] > 0.f)) return glm::vec4(0.f);
  return glm::vec4(g[1] / g[0], g[2] / g[0], g[3] / g[0], g[0]);
}

bool PreIntegrationTable::transparent(float vlo, float vhi) const {
  const std::uint32_t clo = locate(vlo).cell, chi = locate(vhi).cell;
  const std::uint32_t ka = clo == 0 ? 0 : clo - 1;                      // first knot touched
  const std::uint32_t kb = std::min(chi, std::uint32_t(size_ - 1));      // last knot touched
  return opaque_before_[kb + 1] == opaque_before_[ka];
}

LabelPreIntegration make_label_preintegration(const LabelTable& table, const PreIntegrationTable& scene_table) {
  LabelPreIntegration out;
  Label max_value = 0;
  std::size_t own = 0;
  for (const auto& l : table.labels) {
    max_value = std::max(max_value, l.value);
    if (l.visible && !l.use_scene_table && l.transfer_function) ++own;
  }
  out.own.reserve(own);
  out.classes.assign(table.labels.empty() ? 0 : std::size_t(max_value) + 1, LabelPreClass{});
  for (const auto& l : table.labels) {
    LabelPreClass& c = out.classes[l.value];
    if (!l.visible) continue;
    if (l.use_scene_table) {
      c.table = &scene_table;
    } else if (l.transfer_function) {
      out.own.emplace_back(*l.transfer_function);
      c.table = &out.own.back();
    } else {
      c.rgb = glm::vec3(l.rgba);
      c.extinction_per_mm = float(extinction_per_mm(double(l.rgba.a), table.opacity_unit_distance_mm));
    }
  }
  return out;
}

namespace {

bool same_function(const TransferFunction& a, const TransferFunction& b) {
  if (a.opacity_unit_distance_mm != b.opacity_unit_distance_mm || a.points.size() != b.points.size()) return false;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if (a.points[i].value != b.points[i].value || a.points[i].rgba != b.points[i].rgba) return false;
  return true;
}

bool same_labels(const LabelTable& a, const LabelTable& b) {
  if (a.opacity_unit_distance_mm != b.opacity_unit_distance_mm || a.labels.size() != b.labels.size()) return false;
  for (std::size_t i = 0; i < a.labels.size(); ++i) {
    const LabelInfo &x = a.labels[i], &y = b.labels[i];
    if (x.value != y.value || x.rgba != y.rgba || x.visible != y.visible || x.use_scene_table != y.use_scene_table ||
        x.transfer_function.has_value() != y.transfer_function.has_value())
      return false;
    if (x.transfer_function && !same_function(*x.transfer_function, *y.transfer_function)) return false;
  }
  return true;
}

}  // namespace

const PreIntegrationTable& PreIntegrationCache::table(const TransferFunction& tf) {
  if (!have_table_ || !same_function(tf, tf_)) {
    table_ = PreIntegrationTable(tf);
    tf_ = tf;
    have_table_ = true;
    ++table_builds;
  }
  return table_;
}

const LabelPreIntegration& PreIntegrationCache::labels(const LabelTable& labels) {
  if (!have_labels_ || labels_for_build_ != table_builds || !same_labels(labels, label_table_)) {
    labels_ = make_label_preintegration(labels, table_);
    label_table_ = labels;
    have_labels_ = true;
    labels_for_build_ = table_builds;
    ++label_builds;
  }
  return labels_;
}

}  // namespace rvx
