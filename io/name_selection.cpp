#include "io/name_selection.h"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace rvx {

std::vector<std::string> selection_entries(const std::string& list) {
  std::vector<std::string> entries;
  std::stringstream in(list);
  std::string entry;
  while (std::getline(in, entry, ',')) {
    while (!entry.empty() && entry.front() == ' ') entry.erase(entry.begin());
    while (!entry.empty() && entry.back() == ' ') entry.pop_back();
    if (!entry.empty()) entries.push_back(entry);
  }
  return entries;
}

bool selects(const std::string& entry, const std::string& name, int number) {
  const auto same_letter = [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
  };
  return std::equal(entry.begin(), entry.end(), name.begin(), name.end(), same_letter) ||
         std::to_string(number) == entry;
}

}  // namespace rvx
