#include "io/mesh_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "io/atomic_file.h"
#include "io/file_types.h"

namespace rvx {
namespace {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

bool supported(const std::string& ext) { return is_mesh_extension(ext); }

// OpenMesh skips faces whose indices are out of range with a message on stderr; a planning tool
// must refuse such a file instead of showing half a prosthesis. OFF and OBJ are checked here.
std::string check_indices_text(const std::string& path, const std::string& ext) {
  std::ifstream in(path);
  if (!in) return "cannot open file";
  std::string line;
  if (ext == "off") {
    std::size_t nv = 0, nf = 0, ne = 0;
    // Header: "OFF" (maybe with counts on the same line), comments with '#'.
    std::string tok;
    std::vector<std::string> tokens;
    while (tokens.size() < 4 && std::getline(in, line)) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream ls(line);
      while (ls >> tok) tokens.push_back(tok);
    }
    if (tokens.empty() || tokens[0].find("OFF") == std::string::npos) return "not an OFF file (missing OFF header)";
    if (tokens[0] != "OFF") return {};  // COFF, NOFF, binary OFF...: let OpenMesh judge
    if (tokens.size() < 4) return "OFF header is incomplete";
    try {
      nv = std::stoull(tokens[1]);
      nf = std::stoull(tokens[2]);
      ne = std::stoull(tokens[3]);
    } catch (...) {
      return "OFF header counts are not numbers";
    }
    (void)ne;
    std::size_t read_v = 0;
    while (read_v < nv && std::getline(in, line)) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      ++read_v;
    }
    if (read_v < nv) return "file ends before its " + std::to_string(nv) + " vertices";
    std::size_t read_f = 0;
    while (read_f < nf && std::getline(in, line)) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream ls(line);
      long long n;
      if (!(ls >> n)) continue;
      for (long long i = 0; i < n; ++i) {
        long long idx;
        if (!(ls >> idx)) return "face " + std::to_string(read_f) + " is incomplete";
        if (idx < 0 || std::size_t(idx) >= nv)
          return "face " + std::to_string(read_f) + " refers to vertex " + std::to_string(idx) +
                 " but the file has " + std::to_string(nv) + " vertices";
      }
      ++read_f;
    }
    if (read_f < nf) return "file ends before its " + std::to_string(nf) + " faces";
  } else if (ext == "obj") {
    long long nv = 0;
    std::size_t face = 0;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string kind;
      ls >> kind;
      if (kind == "v") ++nv;
      else if (kind == "f") {
        std::string ref;
        while (ls >> ref) {
          long long idx = 0;
          try {
            idx = std::stoll(ref.substr(0, ref.find('/')));
          } catch (...) {
            return "face " + std::to_string(face) + " has a malformed vertex reference";
          }
          const long long resolved = idx < 0 ? nv + idx + 1 : idx;  // negative: relative
          if (resolved < 1 || resolved > nv)
            return "face " + std::to_string(face) + " refers to vertex " + std::to_string(idx) +
                   " but only " + std::to_string(nv) + " vertices precede it";
        }
        ++face;
      }
    }
  }
  return {};
}

}  // namespace

Result<TriangleMesh> read_mesh_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path + ": file not found"};
  if (fs::is_directory(path, ec)) return Error{path + ": is a folder, not a mesh file"};
  const std::string ext = file_extension(path);
  if (!supported(ext))
    return Error{path + ": unsupported mesh format '." + ext + "' (expected .off, .obj, .stl, .ply)"};
  if (fs::file_size(path, ec) == 0) return Error{path + ": file is empty"};
  if (auto why = check_indices_text(path, ext); !why.empty()) return Error{path + ": " + why};

  OMesh om;
  OpenMesh::IO::Options opt;
  // OpenMesh reports problems on its own log stream; silence it and report ours.
  std::streambuf* old_err = std::cerr.rdbuf(nullptr);
  bool ok = false;
  try {
    ok = OpenMesh::IO::read_mesh(om, path, opt);
  } catch (const std::exception& e) {
    std::cerr.rdbuf(old_err);
    return Error{path + ": cannot read mesh (" + std::string(e.what()) + ")"};
  }
  std::cerr.rdbuf(old_err);
  if (!ok) return Error{path + ": not a readable mesh file"};
  if (om.n_faces() == 0) return Error{path + ": mesh has no faces"};

  TriangleMesh mesh;
  mesh.name = fs::path(path).filename().string();
  mesh.vertices.reserve(om.n_vertices());
  for (auto v : om.vertices()) {
    const auto p = om.point(v);
    mesh.vertices.push_back({p[0], p[1], p[2]});
  }
  mesh.triangles.reserve(om.n_faces());
  for (auto f : om.faces()) {
    glm::uvec3 tri;
    int c = 0;
    for (auto v : om.fv_range(f)) {
      if (c < 3) tri[c] = unsigned(v.idx());
      ++c;
    }
    if (c == 3) mesh.triangles.push_back(tri);
  }
  if (auto why = mesh.validate(); !why.empty()) return Error{path + ": " + why};
  return mesh;
}

namespace {

std::optional<std::vector<double>> parse_numbers(const std::string& text, char sep) {
  std::vector<double> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b == std::string::npos) return std::nullopt;
    item = item.substr(b, e - b + 1);
    std::size_t used = 0;
    double v;
    try {
      v = std::stod(item, &used);
    } catch (...) {
      return std::nullopt;
    }
    if (used != item.size() || !std::isfinite(v)) return std::nullopt;
    out.push_back(v);
  }
  return out;
}

}  // namespace

Result<MeshPlacement> parse_mesh_placement(const std::string& spec) {
  const std::string what = "placement '" + spec + "': ";
  if (spec.find('=') != std::string::npos) {
    glm::dvec3 t(0.0), r(0.0), k(1.0);
    std::set<char> seen;
    std::istringstream in(spec);
    std::string part;
    while (std::getline(in, part, ';')) {
      if (part.find_first_not_of(" ") == std::string::npos) continue;
      const auto eq = part.find('=');
      std::string key = part.substr(0, eq);
      key.erase(0, key.find_first_not_of(' '));
      key.erase(key.find_last_not_of(' ') + 1);
      if (eq == std::string::npos || key.size() != 1 || std::string("trs").find(key[0]) == std::string::npos)
        return Error{what + "expected parts t=x,y,z  r=rx,ry,rz  s=k separated by ';', got '" + part + "'"};
      if (!seen.insert(key[0]).second) return Error{what + "'" + key + "' given twice"};
      const auto nums = parse_numbers(part.substr(eq + 1), ',');
      const bool scale_one = key[0] == 's' && nums && nums->size() == 1;
      if (!nums || (nums->size() != 3 && !scale_one))
        return Error{what + "'" + key + "=' needs three numbers" + (key[0] == 's' ? " or one" : "")};
      const glm::dvec3 v = scale_one ? glm::dvec3((*nums)[0]) : glm::dvec3((*nums)[0], (*nums)[1], (*nums)[2]);
      if (key[0] == 't') t = v;
      else if (key[0] == 'r') r = v;
      else k = v;
    }
    if (k.x == 0.0 || k.y == 0.0 || k.z == 0.0) return Error{what + "scale must not be zero"};
    MeshPlacement placement;
    placement.translate_mm = t;
    placement.rotate_deg = r;
    placement.scale = k;
    return placement;
  }
  std::ifstream file(spec);
  if (!file) return Error{what + "not a t=..;r=..;s=.. placement and no such matrix file"};
  std::vector<double> a;
  std::string tok;
  while (file >> tok) {
    for (char& c : tok)
      if (c == ',') c = ' ';
    std::istringstream ts(tok);
    std::string sub;
    while (ts >> sub) {
      const auto v = parse_numbers(sub, '\x01');
      if (!v || v->size() != 1) return Error{spec + ": matrix file holds a non-number '" + sub + "'"};
      a.push_back((*v)[0]);
    }
  }
  if (a.size() != 16) return Error{spec + ": matrix file must hold 16 numbers (4x4, row by row), found " + std::to_string(a.size())};
  glm::dmat4 m;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) m[col][row] = a[std::size_t(row * 4 + col)];
  if (std::abs(a[12]) > 1e-9 || std::abs(a[13]) > 1e-9 || std::abs(a[14]) > 1e-9 || std::abs(a[15] - 1.0) > 1e-9)
    return Error{spec + ": matrix is not affine (last row must be 0 0 0 1)"};
  if (std::abs(glm::determinant(glm::dmat3(m))) < 1e-12) return Error{spec + ": matrix is singular"};
  MeshPlacement placement;
  placement.base = m;
  return placement;
}

Result<glm::dmat4> parse_mesh_transform(const std::string& spec) {
  auto placement = parse_mesh_placement(spec);
  if (!placement) return Error{placement.error()};
  return placement->matrix();
}

Status write_mesh_file(const std::string& path, const TriangleMesh& mesh) {
  const std::string ext = file_extension(path);
  if (!supported(ext)) return Error{path + ": unsupported mesh format '." + ext + "'"};
  OMesh om;
  std::vector<OMesh::VertexHandle> handles;
  for (const auto& v : mesh.vertices) handles.push_back(om.add_vertex({v.x, v.y, v.z}));
  for (const auto& t : mesh.triangles) om.add_face(handles[t.x], handles[t.y], handles[t.z]);
  return write_atomically(path, [&](const std::string& temp) -> Status {
    const std::string tmp_with_ext = temp + "." + ext;
    std::streambuf* old_err = std::cerr.rdbuf(nullptr);
    const bool ok = OpenMesh::IO::write_mesh(om, tmp_with_ext);
    std::cerr.rdbuf(old_err);
    if (!ok) return Error{path + ": cannot write mesh"};
    std::error_code ec;
    std::filesystem::rename(tmp_with_ext, temp, ec);
    return ec ? Status(Error{path + ": " + ec.message()}) : Status(Ok{});
  });
}

}  // namespace rvx
