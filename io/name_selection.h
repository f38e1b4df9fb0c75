#pragma once
// Choosing items of a file by a user's list ("2, Boost"): beams of an RT Plan, ROIs of an RT
// Structure Set. Each entry names an item by its name (any case) or its number.
#include <string>
#include <vector>

namespace rvx {

// The entries of a comma-separated list, blanks around each trimmed, empty entries dropped.
std::vector<std::string> selection_entries(const std::string& list);

// Whether `entry` names the item called `name` with number `number`.
bool selects(const std::string& entry, const std::string& name, int number);

}  // namespace rvx
