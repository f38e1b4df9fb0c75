#include "io/atomic_file.h"

#include "io/file_types.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <unistd.h>

namespace rvx {

namespace {

std::string temp_path_for(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  return (dir / ("." + target.filename().string() + ".tmp" + std::to_string(getpid()))).string();
}

std::string check_target(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return path + ": folder " + dir.string() + " does not exist";
  if (fs::is_directory(target, ec)) return path + ": is a folder, not a file";
  return {};
}

}  // namespace

Status write_together(const std::vector<PendingOutput>& outputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& o : outputs)
    if (auto why = check_target(o.path); !why.empty()) return Error{why};
  std::vector<std::string> temps;
  auto remove_temps = [&] {
    for (const auto& t : temps) fs::remove(t, ec);
  };
  for (const auto& o : outputs) {
    temps.push_back(temp_path_for(o.path));
    Status status = o.write(temps.back());
    if (!status) {
      remove_temps();
      return status;
    }
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    fs::rename(temps[i], outputs[i].path, ec);
    if (ec) {
      const std::string why = ec.message();
      for (std::size_t k = i; k < temps.size(); ++k) fs::remove(temps[k], ec);
      return Error{outputs[i].path + ": cannot write file (" + why + ")"};
    }
  }
  return Ok{};
}

Status write_atomically(const std::string& path,
                        const std::function<Status(const std::string& temp_path)>& write) {
  return write_together({{path, write}});
}

Status write_text_file(const std::string& file, const std::string& text, const std::string& name) {
  std::ofstream out(file, std::ios::binary);
  if (!out) return Error{name + ": cannot open for writing (" + std::string(std::strerror(errno)) + ")"};
  out << text;
  out.close();
  if (!out) return Error{name + ": cannot write (disk full?)"};
  return Ok{};
}

Status write_text_atomically(const std::string& path, const std::string& text) {
  return write_atomically(path, [&](const std::string& temp) { return write_text_file(temp, text, path); });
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
  if (fs::is_directory(path, ec)) return "'" + path + "' is a folder";
  return {};
}

}  // namespace rvx
