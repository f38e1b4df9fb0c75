#pragma once
// JSON input shared by the readers (classification and label tables): parse errors become one
// message naming the file. Private to io/.
#include <nlohmann/json.hpp>

#include <string>

#include "scene/result.h"

namespace rvx {

inline Result<nlohmann::json> parse_json_object(const std::string& text, const std::string& origin) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond double (1e400)
    return Error{origin + ": not valid JSON (" + std::string(e.what()) + ")"};
  }
  if (!doc.is_object()) return Error{origin + ": expected a JSON object"};
  return doc;
}

}  // namespace rvx
