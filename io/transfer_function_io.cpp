#include "io/transfer_function_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"
#include "io/json_document.h"

namespace rvx {

Result<TransferFunction> parse_transfer_function(const std::string& text, const std::string& origin) {
  using nlohmann::json;
  auto parsed = parse_json_object(text, origin);
  if (!parsed) return Error{parsed.error()};
  json& doc = parsed.value();
  TransferFunction tf;
  try {
    if (doc.contains("opacity_unit_distance_mm"))
      tf.opacity_unit_distance_mm = doc.at("opacity_unit_distance_mm").get<double>();
    const bool separate = doc.contains("color") || doc.contains("opacity");
    if (separate) {
      if (doc.contains("points"))
        return Error{origin + ": give either \"points\" or \"color\"/\"opacity\" lists, not both"};
      std::vector<ColorPoint> color;
      std::vector<OpacityPoint> opacity;
      if (doc.contains("color")) {
        if (!doc["color"].is_array()) return Error{origin + ": \"color\" must be an array"};
        for (const auto& p : doc["color"]) {
          const auto& rgb = p.at("rgb");
          if (!rgb.is_array() || rgb.size() != 3)
            return Error{origin + ": each colour point needs \"rgb\" with 3 numbers"};
          color.push_back({p.at("value").get<double>(),
                           {rgb[0].get<float>(), rgb[1].get<float>(), rgb[2].get<float>()}});
        }
      }
      if (doc.contains("opacity")) {
        if (!doc["opacity"].is_array()) return Error{origin + ": \"opacity\" must be an array"};
        for (const auto& p : doc["opacity"])
          opacity.push_back({p.at("value").get<double>(), p.at("alpha").get<float>()});
      }
      for (const auto& c : color)
        if (!std::isfinite(c.value)) return Error{origin + ": colour point with a non-finite value"};
      for (const auto& o : opacity)
        if (!std::isfinite(o.value)) return Error{origin + ": opacity point with a non-finite value"};
      tf = merge_color_opacity(std::move(color), std::move(opacity), tf.opacity_unit_distance_mm);
    } else {
      if (!doc.contains("points") || !doc["points"].is_array())
        return Error{origin + ": missing \"points\" array (or \"color\"/\"opacity\" lists)"};
      for (const auto& p : doc["points"]) {
        ControlPoint cp;
        cp.value = p.at("value").get<double>();
        const auto& rgba = p.at("rgba");
        if (!rgba.is_array() || rgba.size() != 4)
          return Error{origin + ": each point needs \"rgba\" with 4 numbers"};
        for (int c = 0; c < 4; ++c) cp.rgba[c] = rgba[c].get<float>();
        tf.points.push_back(cp);
      }
    }
  } catch (const json::exception& e) {
    return Error{origin + ": malformed classification table (" + std::string(e.what()) + ")"};
  }
  std::stable_sort(tf.points.begin(), tf.points.end(),
                   [](const ControlPoint& a, const ControlPoint& b) { return a.value < b.value; });
  if (auto why = tf.validate(); !why.empty()) return Error{origin + ": " + why};
  return tf;
}

Result<TransferFunction> read_transfer_function(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open classification table"};
  std::ostringstream text;
  text << in.rdbuf();
  return parse_transfer_function(text.str(), path);
}

std::string transfer_function_json(const TransferFunction& tf) {
  nlohmann::json doc;
  doc["opacity_unit_distance_mm"] = tf.opacity_unit_distance_mm;
  doc["points"] = nlohmann::json::array();
  for (const auto& p : tf.points)
    doc["points"].push_back({{"value", p.value}, {"rgba", {p.rgba.r, p.rgba.g, p.rgba.b, p.rgba.a}}});
  return doc.dump(2);
}

Status write_transfer_function(const std::string& path, const TransferFunction& tf) {
  return write_text_atomically(path, transfer_function_json(tf) + "\n");
}

}  // namespace rvx
