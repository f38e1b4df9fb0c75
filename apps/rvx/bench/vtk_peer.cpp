#include "bench/vtk_peer.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>

namespace rvx {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

// The script: RVX_VTK_PEER_SCRIPT, the source tree's (a build tree runs from there), or the
// installed copy beside the executable (bin/../share/rendervox).
std::string peer_script() {
  if (const char* v = std::getenv("RVX_VTK_PEER_SCRIPT"); v && *v) return v;
  std::error_code ec;
#ifdef RVX_VTK_PEER_SCRIPT_SOURCE
  if (fs::exists(RVX_VTK_PEER_SCRIPT_SOURCE, ec)) return RVX_VTK_PEER_SCRIPT_SOURCE;
#endif
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "rendervox" / "vtk_peer.py";
    if (fs::exists(installed, ec)) return installed.string();
  }
  return {};
}

std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path p = fs::path(dirs.substr(start, end - start)) / name;
    if (access(p.c_str(), X_OK) == 0) return p.string();
    start = end + 1;
  }
  return {};
}

const char* type_name(const Volume& v) {
  static constexpr const char* names[] = {"uint8", "int16", "uint16", "float32"};
  return names[v.voxels.index()];
}

}  // namespace

VtkCamera vtk_camera_of(const View& view, const VolumeGeometry& g) {
  // Patient mm -> the volume's frame: q = D^T (p - origin) for the orthonormal direction D, so
  // that voxel ijk sits at spacing * ijk as in vtkImageData.
  const glm::dmat3 to_local = glm::transpose(g.direction);
  auto point = [&](const glm::dvec3& p) { return to_local * (p - g.origin_mm); };
  VtkCamera c;
  c.parallel = view.projection == Projection::parallel;
  c.position = point(view.eye);
  c.focal_point = point(view.eye + view.forward * std::max(view.radius_mm, 1.0) * 2.0);
  c.view_up = to_local * view.up;
  if (c.parallel) {
    c.parallel_scale_mm = 0.5 * double(view.height) * view.pixel_size_mm;
  } else {
    c.view_angle_deg = 2.0 * std::atan(0.5 * double(view.height) / view.focal_px) * 180.0 / 3.14159265358979323846;
  }
  // A reflection maps our right-handed view frame to a left-handed one; VTK builds its right
  // axis as forward x up, so its image comes out mirrored.
  c.mirrored = glm::determinant(g.direction) < 0.0;
  return c;
}

Result<VtkPeer> VtkPeer::start() {
  const std::string script = peer_script();
  if (script.empty()) return Error{"the peer script vtk_peer.py was not found (set RVX_VTK_PEER_SCRIPT)"};
  const std::string python = env_or("RVX_PYTHON", "/usr/bin/python3");
  if (access(python.c_str(), X_OK) != 0) return Error{python + " not found (python3-vtk9 needs Debian's python3)"};
  std::vector<std::string> argv;
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    const std::string xvfb = find_in_path("xvfb-run");
    if (xvfb.empty())
      return Error{"no display and no xvfb-run (VTK's render window needs one; packaging/install-bench-peers.sh installs xvfb)"};
    argv = {xvfb, "-a", "-s", "-screen 0 2048x2048x24 -nolisten tcp", python, script};
  } else {
    argv = {python, script};
  }
  VtkPeer peer;
  std::error_code ec;
  peer.temp_dir_ = (fs::temp_directory_path() / ("rvx_vtk_peer_" + std::to_string(getpid()) + "_" +
                                                 std::to_string(std::chrono::steady_clock::now().time_since_epoch().count())))
                       .string();
  fs::create_directories(peer.temp_dir_, ec);
  if (ec) return Error{"cannot create " + peer.temp_dir_ + ": " + ec.message()};
  int in[2], out[2];
  if (pipe(in) != 0) return Error{std::string("pipe: ") + std::strerror(errno)};
  if (pipe(out) != 0) {
    close(in[0]);
    close(in[1]);
    return Error{std::string("pipe: ") + std::strerror(errno)};
  }
  const std::string log = peer.temp_dir_ + "/peer.log";
  const pid_t pid = fork();
  if (pid < 0) return Error{std::string("fork: ") + std::strerror(errno)};
  if (pid == 0) {
    dup2(in[0], 0);
    dup2(out[1], 1);
    const int err = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err >= 0) dup2(err, 2);
    for (int fd : {in[0], in[1], out[0], out[1]}) close(fd);
    // Its own process group, so that stopping it also stops xvfb-run's X server.
    setpgid(0, 0);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(in[0]);
  close(out[1]);
  peer.pid_ = pid;
  peer.to_child_ = in[1];
  peer.from_child_ = out[0];
  signal(SIGPIPE, SIG_IGN);  // a peer that died must give an error, not end the bench
  auto ready = peer.read_reply(120.0);
  if (!ready) return Error{"VTK peer did not start: " + ready.error()};
  const json j = json::parse(*ready, nullptr, false);
  if (j.is_discarded() || !j.value("ready", false))
    return Error{j.is_discarded() ? "VTK peer: bad reply '" + *ready + "'" : j.value("why", std::string("not ready"))};
  peer.version_ = j.value("vtk", std::string());
  return peer;
}

VtkPeer::VtkPeer(VtkPeer&& o) noexcept { *this = std::move(o); }

VtkPeer& VtkPeer::operator=(VtkPeer&& o) noexcept {
  if (this != &o) {
    stop();
    pid_ = std::exchange(o.pid_, -1);
    to_child_ = std::exchange(o.to_child_, -1);
    from_child_ = std::exchange(o.from_child_, -1);
    buffer_ = std::move(o.buffer_);
    temp_dir_ = std::move(o.temp_dir_);
    o.temp_dir_.clear();
    version_ = std::move(o.version_);
    mirrored_ = o.mirrored_;
  }
  return *this;
}

VtkPeer::~VtkPeer() { stop(); }

void VtkPeer::stop() {
  if (pid_ > 0) {
    if (to_child_ >= 0) {
      const std::string quit = "{\"cmd\": \"quit\"}\n";
      [[maybe_unused]] const auto n = write(to_child_, quit.data(), quit.size());
      close(to_child_);
      to_child_ = -1;
    }
    // Up to 10 s to quit on its own (xvfb-run then stops its server), then the group is killed.
    int status = 0;
    bool gone = false;
    for (int i = 0; i < 100 && !gone; ++i) {
      gone = waitpid(pid_, &status, WNOHANG) == pid_;
      if (!gone) usleep(100000);
    }
    if (!gone) {
      kill(-pid_, SIGTERM);
      waitpid(pid_, &status, 0);
    }
    pid_ = -1;
  }
  if (to_child_ >= 0) close(to_child_);
  if (from_child_ >= 0) close(from_child_);
  to_child_ = from_child_ = -1;
  if (!temp_dir_.empty()) {
    std::error_code ec;
    fs::remove_all(temp_dir_, ec);
    temp_dir_.clear();
  }
}

Result<std::string> VtkPeer::read_reply(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::deque<std::string> other;  // the child's other output, for the error message
  for (;;) {
    for (std::size_t nl = buffer_.find('\n'); nl != std::string::npos; nl = buffer_.find('\n')) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      if (line.rfind("RVXPEER ", 0) == 0) return line.substr(8);
      if (!line.empty()) {
        other.push_back(line);
        if (other.size() > 3) other.pop_front();
      }
    }
    const auto left = std::chrono::duration<double, std::milli>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) return Error{"no reply within " + std::to_string(int(timeout_s)) + " s"};
    pollfd p{from_child_, POLLIN, 0};
    const int r = poll(&p, 1, int(std::min(left, 1e9)));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    char chunk[4096];
    const ssize_t n = read(from_child_, chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, std::size_t(n));
      continue;
    }
    std::string why = "the peer exited";
    std::ifstream log(temp_dir_ + "/peer.log");
    std::string line;
    while (std::getline(log, line))
      if (!line.empty()) {
        other.push_back(line);
        if (other.size() > 3) other.pop_front();
      }
    for (const auto& l : other) why += " | " + l;
    return Error{why};
  }
}

Result<std::string> VtkPeer::call(const std::string& line, double timeout_s) {
  if (pid_ <= 0) return Error{"the peer is not running"};
  const std::string msg = line + "\n";
  std::size_t sent = 0;
  while (sent < msg.size()) {
    const ssize_t n = write(to_child_, msg.data() + sent, msg.size() - sent);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return Error{"the peer stopped reading"};
    sent += std::size_t(n);
  }
  auto reply = read_reply(timeout_s);
  if (!reply) return reply;
  const json j = json::parse(*reply, nullptr, false);
  if (j.is_discarded()) return Error{"bad reply from the peer: " + *reply};
  if (j.contains("ok") && !j["ok"].get<bool>()) return Error{"VTK: " + j.value("why", std::string("failed"))};
  return reply;
}

Status VtkPeer::load(const Volume& volume) {
  const std::string raw = temp_dir_ + "/volume.raw";
  {
    std::ofstream f(raw, std::ios::binary);
    std::visit([&](const auto& v) { f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(v[0]))); },
               volume.voxels);
    if (!f) return Error{"cannot write " + raw};
  }
  const auto& g = volume.geometry;
  const json c = {{"cmd", "load"},
                  {"raw", raw},
                  {"dims", {g.dims.x, g.dims.y, g.dims.z}},
                  {"spacing", vec(g.spacing_mm)},
                  {"type", type_name(volume)}};
  auto r = call(c.dump(), 300.0);
  std::error_code ec;
  fs::remove(raw, ec);  // VTK holds its own copy now
  if (!r) return Error{r.error()};
  return Ok{};
}

Status VtkPeer::setup(const VtkRenderSetup& s) {
  json points = json::array();
  for (const auto& p : s.table.points) points.push_back({p.value, p.rgba.r, p.rgba.g, p.rgba.b, p.rgba.a});
  const json c = {{"cmd", "setup"},
                  {"points", points},
                  {"opacity_unit_distance_mm", s.table.opacity_unit_distance_mm},
                  {"step_mm", s.step_mm},
                  {"shading", s.shading},
                  {"phong", {s.ambient, s.diffuse, s.specular, s.specular_power}},
                  {"threads", s.threads},
                  {"width", s.width},
                  {"height", s.height},
                  {"background", {s.background.r, s.background.g, s.background.b}},
                  {"camera",
                   {{"position", vec(s.camera.position)},
                    {"focal_point", vec(s.camera.focal_point)},
                    {"view_up", vec(s.camera.view_up)},
                    {"parallel", s.camera.parallel},
                    {"parallel_scale", s.camera.parallel_scale_mm},
                    {"view_angle_deg", s.camera.view_angle_deg}}}};
  auto r = call(c.dump(), 60.0);
  if (!r) return Error{r.error()};
  mirrored_ = s.camera.mirrored;
  return Ok{};
}

Result<VtkFrameTimes> VtkPeer::render(int frames) {
  // The first frame of a setup compiles shaders and, with shading, computes VTK's gradients.
  auto r = call(json{{"cmd", "render"}, {"frames", frames}}.dump(), 120.0 + 30.0 * frames);
  if (!r) return Error{r.error()};
  const json j = json::parse(*r);
  VtkFrameTimes t;
  t.wall_ms = j.at("wall_ms").get<std::vector<double>>();
  t.mapper_ms = j.at("mapper_ms").get<std::vector<double>>();
  return t;
}

Result<Image> VtkPeer::image() {
  const std::string path = temp_dir_ + "/frame.raw";
  auto r = call(json{{"cmd", "image"}, {"path", path}}.dump(), 60.0);
  if (!r) return Error{r.error()};
  const json j = json::parse(*r);
  const int w = j.at("width").get<int>(), h = j.at("height").get<int>();
  const bool bottom_up = j.value("rows", std::string("top-down")) == "bottom-up";
  std::ifstream f(path, std::ios::binary);
  std::vector<unsigned char> rgb(std::size_t(w) * std::size_t(h) * 3);
  f.read(reinterpret_cast<char*>(rgb.data()), std::streamsize(rgb.size()));
  if (!f) return Error{"VTK's image " + path + " is shorter than " + std::to_string(rgb.size()) + " bytes"};
  std::error_code ec;
  fs::remove(path, ec);
  Image img(w, h, glm::vec4(0.f));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t row = std::size_t(bottom_up ? h - 1 - y : y);
      const std::size_t src = (row * std::size_t(w) + std::size_t(mirrored_ ? w - 1 - x : x)) * 3;
      img.at(x, y) = glm::vec4(rgb[src] / 255.f, rgb[src + 1] / 255.f, rgb[src + 2] / 255.f, 1.f);
    }
  return img;
}

}  // namespace rvx
