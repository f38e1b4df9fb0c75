#include "cli/rt_spec.h"

#include <sstream>
#include <vector>

#include "cli/parse.h"

namespace rvx {
namespace {

// key -> its values (the comma-separated items after "key=" up to the next "key=").
using Entries = std::vector<std::pair<std::string, std::vector<std::string>>>;

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

Result<Entries> split(const std::string& spec) {
  Entries out;
  std::size_t start = 0;
  while (start <= spec.size()) {
    std::size_t end = spec.find(',', start);
    if (end == std::string::npos) end = spec.size();
    const std::string item = spec.substr(start, end - start);
    const auto eq = item.find('=');
    if (eq != std::string::npos) {
      const std::string key = item.substr(0, eq);
      if (key.empty()) return Error{"'" + item + "': a key is missing before '='"};
      for (const auto& e : out)
        if (e.first == key) return Error{key + ": given twice"};
      out.push_back({key, {item.substr(eq + 1)}});
    } else if (out.empty()) {
      return Error{"expected key=value, got '" + item + "'"};
    } else {
      out.back().second.push_back(item);
    }
    start = end + 1;
  }
  return out;
}

struct Reader {
  Entries entries;
  std::vector<bool> used;
  explicit Reader(Entries e) : entries(std::move(e)), used(entries.size(), false) {}

  bool has(const std::string& key) const {
    for (const auto& e : entries)
      if (e.first == key) return true;
    return false;
  }
  const std::vector<std::string>* find(const std::string& key) {
    for (std::size_t i = 0; i < entries.size(); ++i)
      if (entries[i].first == key) {
        used[i] = true;
        return &entries[i].second;
      }
    return nullptr;
  }
  // n numbers for `key` into out; "" or the problem.
  std::string numbers(const std::string& key, std::size_t n, double* out, const char* names) {
    const auto* v = find(key);
    if (!v) return {};
    if (v->size() != n)
      return key + ": expected " + std::to_string(n) + (n == 1 ? " number" : " numbers") + (names[0] ? " " : "") +
             names + ", got " + std::to_string(v->size());
    for (std::size_t i = 0; i < n; ++i) {
      const auto x = parse_number((*v)[i]);
      if (!x) return key + ": expected a number, got '" + (*v)[i] + "'";
      out[i] = *x;
    }
    return {};
  }
  std::string single(const std::string& key, std::string& out) {
    const auto* v = find(key);
    if (!v) return {};
    if (v->size() != 1) return key + ": expected one value";
    out = (*v)[0];
    return {};
  }
  std::string unknown(const char* known) const {
    for (std::size_t i = 0; i < entries.size(); ++i)
      if (!used[i]) return entries[i].first + ": unknown key (known: " + known + ")";
    return {};
  }
};

std::string on_off(const std::string& key, const std::string& text, std::optional<bool>& out) {
  if (text == "on") out = true;
  else if (text == "off") out = false;
  else return key + ": expected on or off, got '" + text + "'";
  return {};
}

// The style keys shared by --beam and --beam-style.
std::string read_style(Reader& r, BeamStyle& style) {
  std::string text;
  if (auto why = r.single("color", text); !why.empty()) return why;
  if (!text.empty()) {
    auto c = parse_hex_color(text);
    if (!c) return "color: expected #RRGGBB, got '" + text + "'";
    style.color = *c;
  }
  text.clear();
  if (auto why = r.single("surface", text); !why.empty()) return why;
  if (!text.empty())
    if (auto why = on_off("surface", text, style.surface); !why.empty()) return why;
  text.clear();
  if (auto why = r.single("highlight", text); !why.empty()) return why;
  if (!text.empty())
    if (auto why = on_off("highlight", text, style.highlight); !why.empty()) return why;
  for (const char* key : {"opacity", "tint"}) {
    if (!r.has(key)) continue;
    double v = 0.0;
    if (auto why = r.numbers(key, 1, &v, ""); !why.empty()) return why;
    if (!(v >= 0.0 && v <= 1.0)) return std::string(key) + ": expected a value in 0..1, got " + fmt(v);
    (std::string(key) == "opacity" ? style.surface_opacity : style.tint_strength) = float(v);
  }
  return {};
}

}  // namespace

Result<ManualBeam> parse_beam_spec(const std::string& spec, int number) {
  auto entries = split(spec);
  if (!entries) return Error{entries.error()};
  Reader r(std::move(entries.value()));
  ManualBeam m;
  m.beam.number = number;
  m.beam.name = "beam " + std::to_string(number);
  BeamControlPoint cp;
  double iso[3], jaws[4];
  for (const char* required : {"gantry", "iso", "jaws"})
    if (!r.find(required)) return Error{std::string(required) + ": required"};
  if (auto why = r.numbers("gantry", 1, &cp.gantry_deg, ""); !why.empty()) return Error{why};
  if (auto why = r.numbers("collimator", 1, &cp.collimator_deg, ""); !why.empty()) return Error{why};
  if (auto why = r.numbers("couch", 1, &cp.couch_deg, ""); !why.empty()) return Error{why};
  if (auto why = r.numbers("iso", 3, iso, "x,y,z"); !why.empty()) return Error{why};
  if (auto why = r.numbers("jaws", 4, jaws, "x1,x2,y1,y2"); !why.empty()) return Error{why};
  if (auto why = r.numbers("sad", 1, &m.beam.sad_mm, ""); !why.empty()) return Error{why};
  cp.isocenter_mm = {iso[0], iso[1], iso[2]};
  cp.x1_mm = jaws[0];
  cp.x2_mm = jaws[1];
  cp.y1_mm = jaws[2];
  cp.y2_mm = jaws[3];
  if (auto why = r.single("name", m.beam.name); !why.empty()) return Error{why};
  std::string position;
  if (auto why = r.single("position", position); !why.empty()) return Error{why};
  if (!position.empty()) {
    const auto p = parse_patient_position(position);
    if (!p) return Error{"position: expected HFS, HFP, FFS, FFP, HFDR, HFDL, FFDR or FFDL, got '" + position + "'"};
    m.beam.patient_position = *p;
  }
  if (auto why = read_style(r, m.style); !why.empty()) return Error{why};
  if (auto why = r.unknown("gantry, collimator, couch, iso, jaws, sad, name, position, color, surface, highlight, "
                           "opacity, tint");
      !why.empty())
    return Error{why};
  m.beam.control_points = {cp};
  return m;
}

Result<TargetSphere> parse_sphere_spec(const std::string& spec) {
  auto entries = split(spec);
  if (!entries) return Error{entries.error()};
  Reader r(std::move(entries.value()));
  TargetSphere t;
  for (const char* required : {"center", "radius"})
    if (!r.find(required)) return Error{std::string(required) + ": required"};
  double c[3];
  if (auto why = r.numbers("center", 3, c, "x,y,z"); !why.empty()) return Error{why};
  t.center_mm = {c[0], c[1], c[2]};
  if (auto why = r.numbers("radius", 1, &t.radius_mm, ""); !why.empty()) return Error{why};
  std::string text;
  if (auto why = r.single("color", text); !why.empty()) return Error{why};
  if (!text.empty()) {
    auto col = parse_hex_color(text);
    if (!col) return Error{"color: expected #RRGGBB, got '" + text + "'"};
    t.color = *col;
  }
  if (r.has("opacity")) {
    double a = 0.0;
    if (auto why = r.numbers("opacity", 1, &a, ""); !why.empty()) return Error{why};
    if (!(a >= 0.0 && a <= 1.0)) return Error{"opacity: expected a value in 0..1, got " + fmt(a)};
    t.opacity = float(a);
  }
  if (auto why = r.unknown("center, radius, color, opacity"); !why.empty()) return Error{why};
  return t;
}

Result<std::pair<std::string, BeamStyle>> parse_beam_style(const std::string& spec) {
  std::string beam, rest = spec;
  // "AP:surface=off": a beam name (no '=' before the colon).
  if (const auto colon = spec.find(':'); colon != std::string::npos && spec.find('=') > colon) {
    beam = spec.substr(0, colon);
    rest = spec.substr(colon + 1);
    if (beam.empty()) return Error{"expected BEAM:key=value, got an empty beam name"};
  }
  auto entries = split(rest);
  if (!entries) return Error{entries.error()};
  Reader r(std::move(entries.value()));
  BeamStyle style;
  if (auto why = read_style(r, style); !why.empty()) return Error{why};
  if (auto why = r.unknown("color, surface, highlight, opacity, tint"); !why.empty()) return Error{why};
  return std::pair{beam, style};
}

}  // namespace rvx
