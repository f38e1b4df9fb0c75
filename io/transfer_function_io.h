#pragma once
// Classification tables as JSON:
//   {"opacity_unit_distance_mm": 1.0,
//    "points": [{"value": 0, "rgba": [0,0,0,0]}, {"value": 100, "rgba": [1,1,1,0.5]}]}
// rgba in 0..1; the opacity is that of one unit distance of material.
// Or separate curves, each optional (merged exactly, see merge_color_opacity):
//   {"opacity_unit_distance_mm": 1.0,
//    "color":   [{"value": 0, "rgb": [0,0,0]}, {"value": 100, "rgb": [1,0.8,0.7]}],
//    "opacity": [{"value": 20, "alpha": 0}, {"value": 100, "alpha": 0.3}]}
#include <string>

#include "scene/classification.h"
#include "scene/result.h"

namespace rvx {

Result<TransferFunction> read_transfer_function(const std::string& path);
Result<TransferFunction> parse_transfer_function(const std::string& json_text, const std::string& origin);
// The table as JSON in the "points" form above (values and components exactly, read back equal).
std::string transfer_function_json(const TransferFunction& tf);
Status write_transfer_function(const std::string& path, const TransferFunction& tf);

}  // namespace rvx
