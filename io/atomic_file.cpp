#include "io/atomic_file.h"

#include "io/file_types.h"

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

std::string check_output_path(const std::string& path, const char* extension) {
  return check_output_path(path, std::span<const char* const>(&extension, 1));
}

std::string check_output_path(const std::string& path, std::span<const char* const> extensions) {
  namespace fs = std::filesystem;
  const std::string ext = file_extension(path);
  if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end())
    return "must end in " + extension_list(extensions) + ", not '" + path + "'";
  const fs::path parent = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) return "folder '" + parent.string() + "' does not exist";
  return {};
}

}  // namespace rvx
