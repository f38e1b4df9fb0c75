#pragma once
// Label tables (label value -> name, colour, opacity, visibility, optional own classification).
//
// Own JSON form:
//   {"opacity_unit_distance_mm": 1.0,
//    "labels": [{"value": 1, "name": "tumour", "rgba": [1, 0.2, 0.1, 0.5], "visible": true},
//               {"value": 2, "name": "bone", "tf": "ct-bone"},             // a preset
//               {"value": 3, "name": "brain", "tf": {"points": [...]}},    // a table (as --tf)
//               {"value": 4, "name": "rest", "tf": "scene"},               // the scene's table
//               {"value": 5, "visible": false}]}
// Label values missing from a table are hidden.
//
// mricron atlas files (e.g. /usr/share/mricron/templates/aal.nii.txt and aal.nii.lut):
//   .txt  one label per line: "<value> <name> [anything]", space or tab separated, CRLF allowed;
//         colours come from the .lut beside it (same name, .txt -> .lut) when there is one.
//   .lut  768 bytes: 256 red, then 256 green, then 256 blue bytes, indexed by label value
//         (ImageJ/MRIcron layout); alone it gives labels 1..255 named by number.
// Atlas labels are visible with opacity `atlas_alpha` per mm (the files carry no opacity).
#include <string>

#include "scene/label_volume.h"
#include "scene/result.h"

namespace rvx {

// By extension: .json, .txt, .lut. `lo`/`hi`: the intensity range, for relative (MR) presets.
Result<LabelTable> read_label_table(const std::string& path, double lo = 0.0, double hi = 1.0,
                                    float atlas_alpha = 0.15f);
Result<LabelTable> parse_label_table_json(const std::string& json_text, const std::string& origin,
                                          double lo = 0.0, double hi = 1.0);
Result<LabelTable> parse_mricron_text(const std::string& text, const std::string& origin,
                                      float atlas_alpha = 0.15f);
// The table in the JSON form above (own tables inline), read back equal by parse_label_table_json.
std::string label_table_json(const LabelTable& table);
// Applies a 768-byte LUT's colours to `table` (adding labels 1..255 when it is empty).
Status apply_mricron_lut(const std::string& bytes, const std::string& origin, LabelTable& table,
                         float atlas_alpha = 0.15f);

}  // namespace rvx
