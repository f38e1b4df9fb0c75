#include "io/atomic_file.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <unistd.h>

namespace rvx {

Status write_atomically(const std::string& path,
                        const std::function<Status(const std::string& temp_path)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error{path + ": folder " + dir.string() + " does not exist"};
  const fs::path temp = dir / ("." + target.filename().string() + ".tmp" + std::to_string(getpid()));
  Status status = write(temp.string());
  if (!status) {
    fs::remove(temp, ec);
    return status;
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    return Error{path + ": cannot write file (" + ec.message() + ")"};
  }
  return Ok{};
}

Status write_text_atomically(const std::string& path, const std::string& text) {
  return write_atomically(path, [&](const std::string& temp) -> Status {
    std::ofstream out(temp, std::ios::binary);
    out << text;
    out.close();
    if (!out) return Error{path + ": cannot write (disk full?)"};
    return Ok{};
  });
}

std::string file_extension(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* dbl : {".nii.gz", ".tar.gz"})
    if (name.size() > std::string(dbl).size() && name.ends_with(dbl)) return std::string(dbl + 1);
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(dot + 1);
}

}  // namespace rvx
