// Peak memory of loading a 512x512x600 16-bit CT series (the target: peak RSS <= 1.3x the voxel
// bytes + 100 MB). Generates the series once into a folder (slow: ~300 MB of files), then
// loads it in a fresh process so the generation does not count, and reports VmHWM.
//
//   dicom_load_memory [--dir DIR] [--size N] [--slices K]
// Exit status 0 when the target is met. Labelled `slow` in ctest; not in the default set.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "cli/parse.h"
#include "dicom_test_writer.h"
#include "io/volume_io.h"
#include "render/timing.h"

namespace fs = std::filesystem;

namespace {

long status_kib(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(field);
  while (std::getline(in, line))
    if (line.compare(0, n, field) == 0) return std::stol(line.substr(n + 1));
  return -1;
}

int load(const std::string& dir) {
  const long rss_before = status_kib("VmRSS");
  const auto t0 = rvx::Clock::now();
  auto v = rvx::read_volume(dir);
  const double load_ms = rvx::ms_since(t0);
  if (!v) {
    std::cerr << v.error() << "\n";
    return 2;
  }
  const double voxel_mb = double(v->voxel_bytes()) / 1e6;
  const double peak_mb = double(status_kib("VmHWM")) * 1024.0 / 1e6;
  const double limit_mb = 1.3 * voxel_mb + 100.0;
  std::printf("{\"dims\": [%d, %d, %d], \"datatype\": \"%s\", \"voxel_mb\": %.1f, \"rss_before_load_mb\": %.1f, "
              "\"peak_rss_mb\": %.1f, \"limit_mb\": %.1f, \"load_s\": %.2f, \"within_target\": %s}\n",
              v->geometry.dims.x, v->geometry.dims.y, v->geometry.dims.z, v->datatype_name(), voxel_mb,
              double(rss_before) * 1024.0 / 1e6, peak_mb, limit_mb, load_ms / 1000.0,
              peak_mb <= limit_mb ? "true" : "false");
  return peak_mb <= limit_mb ? 0 : 1;
}

void generate(const std::string& dir, int size, int slices) {
  fs::create_directories(dir);
  rvx::test::SliceSpec p;
  p.series_uid = "1.2.826.0.1.3680043.9.9999.1";
  p.rows = p.columns = size;
  p.row_spacing = p.column_spacing = 0.7;
  p.intercept = -1024;
  p.pixels.resize(std::size_t(size) * size);
  for (int s = 0; s < slices; ++s) {
    p.instance_number = s + 1;
    p.position = {-179.0, -179.0, 0.625 * s};
    // A water cylinder with a bone ring, in stored values (HU + 1024).
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        const double x = i - size / 2.0, y = j - size / 2.0, r = std::sqrt(x * x + y * y) / (size / 2.0);
        p.pixels[std::size_t(j) * size + i] = r > 0.9 ? 0 : r > 0.8 ? 1024 + 1200 : 1024 + (i + j + s) % 80;
      }
    rvx::test::write_dicom(dir + "/slice" + std::to_string(s) + ".dcm", p);
  }
  std::ofstream(dir + "/.complete") << size << " " << slices << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = (fs::temp_directory_path() / "rvx_ct_512x512x600").string();
  int size = 512, slices = 600;
  bool child = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dir" && i + 1 < argc) dir = argv[++i];
    else if ((a == "--size" || a == "--slices") && i + 1 < argc) {
      const auto n = rvx::parse_int(argv[++i]);
      if (!n || *n <= 0) {
        std::cerr << a << ": expected a positive count, got '" << argv[i] << "'\n";
        return 2;
      }
      (a == "--size" ? size : slices) = *n;
    } else if (a == "--load-only") child = true;
    else {
      std::cerr << "usage: dicom_load_memory [--dir DIR] [--size N] [--slices K]\n";
      return 2;
    }
  }
  if (child) return load(dir);
  std::string stamp;
  std::ifstream(dir + "/.complete") >> stamp;
  if (stamp != std::to_string(size)) {
    std::cerr << "generating " << size << "x" << size << "x" << slices << " CT series in " << dir << " ...\n";
    fs::remove_all(dir);
    generate(dir, size, slices);
  }
  // A fresh process: its peak RSS is the load's alone.
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/proc/self/exe", argv[0], "--load-only", "--dir", dir.c_str(), static_cast<char*>(nullptr));
    _exit(3);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 4;
}
