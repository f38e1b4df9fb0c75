#include "io/transfer_function_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace rvx {

Result<TransferFunction> parse_transfer_function(const std::string& text, const std::string& origin) {
  using nlohmann::json;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    return Error{origin + ": not valid JSON (" + std::string(e.what()) + ")"};
  }
  if (!doc.is_object()) return Error{origin + ": expected a JSON object"};
  TransferFunction tf;
  try {
    if (doc.contains("opacity_unit_distance_mm"))
      tf.opacity_unit_distance_mm = doc.at("opacity_unit_distance_mm").get<double>();
    if (!doc.contains("points") || !doc["points"].is_array())
      return Error{origin + ": missing \"points\" array"};
    for (const auto& p : doc["points"]) {
      ControlPoint cp;
      cp.value = p.at("value").get<double>();
      const auto& rgba = p.at("rgba");
      if (!rgba.is_array() || rgba.size() != 4)
        return Error{origin + ": each point needs \"rgba\" with 4 numbers"};
      for (int c = 0; c < 4; ++c) cp.rgba[c] = rgba[c].get<float>();
      tf.points.push_back(cp);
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

}  // namespace rvx
