#include "io/input_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace rvx {
namespace {

std::string gib(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GiB", double(bytes) / double(1ull << 30));
  return buf;
}

}  // namespace

std::uint64_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : 0;
}

std::string check_memory(std::uint64_t peak_bytes, const char* what) {
  const std::uint64_t avail = available_memory_bytes();
  if (avail && peak_bytes > avail)
    return std::string("needs ") + gib(peak_bytes) + " of memory for " + what + " (" + gib(avail) + " available)";
  return {};
}

std::string check_input_file(const std::string& path, const char* what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return path + (errno == ENOENT || errno == ENOTDIR ? ": file not found" : ": cannot open (" + std::string(std::strerror(errno)) + ")");
  if (S_ISDIR(st.st_mode)) return path + ": is a folder, not a " + what + " file";
  if (!S_ISREG(st.st_mode)) return path + ": not a regular file (a pipe or device cannot be read as a " + what + ")";
  if (st.st_size == 0) return path + ": file is empty";
  if (::access(path.c_str(), R_OK) != 0) return path + ": cannot open (" + std::string(std::strerror(errno)) + ")";
  return {};
}

Result<std::string> read_input_file(const std::string& path, const char* what) {
  if (auto why = check_input_file(path, what); !why.empty()) return Error{why};
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return Error{path + ": cannot open (" + std::string(std::strerror(errno)) + ")"};
  const auto size = std::uint64_t(in.tellg());
  if (auto why = check_memory(size, "reading the file"); !why.empty()) return Error{path + ": " + why};
  std::string bytes(size, '\0');
  in.seekg(0);
  in.read(bytes.data(), std::streamsize(size));
  if (std::uint64_t(in.gcount()) != size) return Error{path + ": cannot read the whole file (read error)"};
  return bytes;
}

}  // namespace rvx
