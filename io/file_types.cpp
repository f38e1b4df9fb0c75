#include "io/file_types.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace rvx {

std::string file_extension(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* dbl : {".nii.gz", ".tar.gz"})
    if (name.size() > std::string(dbl).size() && name.ends_with(dbl)) return std::string(dbl + 1);
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(dot + 1);
}

bool is_itk_volume_extension(const std::string& extension) {
  return std::find(kItkVolumeExtensionList.begin(), kItkVolumeExtensionList.end(), extension) !=
         kItkVolumeExtensionList.end();
}

std::string extension_list(std::span<const char* const> extensions) {
  std::string text;
  for (std::size_t i = 0; i < extensions.size(); ++i) {
    if (i > 0) text += i + 1 == extensions.size() ? " or " : ", ";
    text += std::string(".") + extensions[i];
  }
  return text;
}

bool is_mesh_extension(const std::string& extension) {
  return extension == "off" || extension == "obj" || extension == "stl" || extension == "ply";
}

}  // namespace rvx
