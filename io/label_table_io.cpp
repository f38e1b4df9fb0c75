#include "io/label_table_io.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"
#include "io/file_types.h"
#include "io/json_document.h"
#include "io/transfer_function_io.h"

namespace rvx {
namespace {

Result<std::string> read_whole(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error{path + ": file not found"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open " + what};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Result<LabelTable> parse_label_table_json(const std::string& text, const std::string& origin,
                                          double lo, double hi) {
  using nlohmann::json;
  auto parsed = parse_json_object(text, origin);
  if (!parsed) return Error{parsed.error()};
  json& doc = parsed.value();
  if (!doc.contains("labels") || !doc["labels"].is_array())
    return Error{origin + ": expected an object with a \"labels\" array"};
  LabelTable table;
  try {
    if (doc.contains("opacity_unit_distance_mm"))
      table.opacity_unit_distance_mm = doc["opacity_unit_distance_mm"].get<double>();
    for (const auto& e : doc["labels"]) {
      LabelInfo l;
      const auto v = e.at("value").get<double>();
      if (!(v >= 0 && v <= 65535 && v == double(long(v))))
        return Error{origin + ": label value " + e.at("value").dump() + " is not an integer 0..65535"};
      l.value = Label(v);
      l.name = e.value("name", "label " + std::to_string(l.value));
      l.visible = e.value("visible", true);
      if (e.contains("rgba")) {
        const auto& rgba = e["rgba"];
        if (!rgba.is_array() || rgba.size() != 4)
          return Error{origin + ": label " + std::to_string(l.value) + ": \"rgba\" needs 4 numbers"};
        for (int c = 0; c < 4; ++c) l.rgba[c] = rgba[c].get<float>();
      }
      if (e.contains("tf")) {
        const auto& tf = e["tf"];
        if (tf.is_string()) {
          const std::string name = tf.get<std::string>();
          if (name == "scene") {
            l.use_scene_table = true;
          } else if (auto p = preset_transfer_function(name, lo, hi)) {
            l.transfer_function = *p;
          } else {
            return Error{origin + ": label " + std::to_string(l.value) + ": unknown preset '" + name + "'"};
          }
        } else {
          auto parsed = parse_transfer_function(tf.dump(), origin + " (label " + std::to_string(l.value) + ")");
          if (!parsed) return Error{parsed.error()};
          l.transfer_function = std::move(parsed.value());
        }
      }
      table.labels.push_back(std::move(l));
    }
  } catch (const json::exception& e) {
    return Error{origin + ": malformed label table (" + std::string(e.what()) + ")"};
  }
  if (auto why = table.validate(); !why.empty()) return Error{origin + ": " + why};
  return table;
}

Result<LabelTable> parse_mricron_text(const std::string& text, const std::string& origin,
                                      float atlas_alpha) {
  LabelTable table;
  std::istringstream lines(text);
  std::string line;
  int line_no = 0;
  while (std::getline(lines, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream fields(line);
    std::string value_text, name;
    if (!(fields >> value_text)) continue;  // blank line
    if (value_text[0] == '#') continue;
    fields >> name;
    std::size_t used = 0;
    long v = -1;
    try {
      v = std::stol(value_text, &used);
    } catch (...) {
      used = 0;
    }
    if (used != value_text.size() || v < 0 || v > 65535)
      return Error{origin + ": line " + std::to_string(line_no) + ": expected '<label value> <name>', got '" +
                   line + "'"};
    LabelInfo l;
    l.value = Label(v);
    l.name = name.empty() ? "label " + value_text : name;
    l.rgba = glm::vec4(1.f, 1.f, 1.f, atlas_alpha);
    l.visible = v != 0;  // 0 is the atlas' background ("Unclassified")
    table.labels.push_back(std::move(l));
  }
  if (table.labels.empty()) return Error{origin + ": no labels in the file"};
  if (auto why = table.validate(); !why.empty()) return Error{origin + ": " + why};
  return table;
}

Status apply_mricron_lut(const std::string& bytes, const std::string& origin, LabelTable& table,
                         float atlas_alpha) {
  if (bytes.size() != 768)
    return Error{origin + ": expected a 768-byte colour table (256 R, G, B), file has " +
                 std::to_string(bytes.size()) + " bytes"};
  auto channel = [&](int c, int i) { return float(static_cast<unsigned char>(bytes[std::size_t(c * 256 + i)])) / 255.f; };
  if (table.labels.empty())
    for (int i = 1; i < 256; ++i)
      table.labels.push_back({Label(i), "label " + std::to_string(i), glm::vec4(1.f, 1.f, 1.f, atlas_alpha),
                              true, std::nullopt, false});
  for (auto& l : table.labels)
    if (l.value < 256) l.rgba = glm::vec4(channel(0, l.value), channel(1, l.value), channel(2, l.value), l.rgba.a);
  return Ok{};
}

Result<LabelTable> read_label_table(const std::string& path, double lo, double hi, float atlas_alpha) {
  const std::string ext = file_extension(path);
  if (ext == "json") {
    auto text = read_whole(path, "label table");
    if (!text) return Error{text.error()};
    return parse_label_table_json(*text, path, lo, hi);
  }
  if (ext == "txt") {
    auto text = read_whole(path, "label table");
    if (!text) return Error{text.error()};
    auto table = parse_mricron_text(*text, path, atlas_alpha);
    if (!table) return table;
    const std::string lut = path.substr(0, path.size() - 3) + "lut";
    std::error_code ec;
    if (std::filesystem::exists(lut, ec)) {
      auto bytes = read_whole(lut, "colour table");
      if (!bytes) return Error{bytes.error()};
      if (auto st = apply_mricron_lut(*bytes, lut, *table, atlas_alpha); !st) return Error{st.error()};
    }
    return table;
  }
  if (ext == "lut") {
    auto bytes = read_whole(path, "colour table");
    if (!bytes) return Error{bytes.error()};
    LabelTable table;
    if (auto st = apply_mricron_lut(*bytes, path, table, atlas_alpha); !st) return Error{st.error()};
    return table;
  }
  return Error{path + ": unsupported label table format '." + ext + "' (expected .json, .txt, .lut)"};
}

std::string label_table_json(const LabelTable& table) {
  using nlohmann::json;
  json doc;
  doc["opacity_unit_distance_mm"] = table.opacity_unit_distance_mm;
  doc["labels"] = json::array();
  for (const auto& l : table.labels) {
    json e = {{"value", l.value}, {"name", l.name}, {"rgba", {l.rgba.r, l.rgba.g, l.rgba.b, l.rgba.a}},
              {"visible", l.visible}};
    if (l.use_scene_table) e["tf"] = "scene";
    else if (l.transfer_function) e["tf"] = json::parse(transfer_function_json(*l.transfer_function));
    doc["labels"].push_back(std::move(e));
  }
  return doc.dump(2);
}

}  // namespace rvx
