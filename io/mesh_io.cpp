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
#include "io/input_file.h"
#include "io/mesh_parsers.h"

namespace rvx {
namespace {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

bool supported(const std::string& ext) { return is_mesh_extension(ext); }

}  // namespace

// Read with io/mesh_parsers (strict, our own); OpenMesh writes.
Result<TriangleMesh> read_mesh_file(const std::string& path) {
  namespace fs = std::filesystem;
  if (auto why = check_input_file(path, "mesh"); !why.empty()) return Error{why};
  const std::string ext = file_extension(path);
  if (!supported(ext))
    return Error{path + ": unsupported mesh format '." + ext + "' (expected .off, .obj, .stl, .ply)"};
  auto bytes = read_input_file(path, "mesh");
  if (!bytes) return Error{bytes.error()};
  auto mesh = parse_mesh(*bytes, ext);
  if (!mesh) return Error{path + ": " + mesh.error()};
  mesh->name = fs::path(path).filename().string();
  if (auto why = mesh->validate(); !why.empty()) return Error{path + ": " + why};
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
    // OpenMesh's writers announce themselves on std::cout and complain on std::cerr.
    std::streambuf* old_err = std::cerr.rdbuf(nullptr);
    std::streambuf* old_out = std::cout.rdbuf(nullptr);
    const bool ok = OpenMesh::IO::write_mesh(om, tmp_with_ext);
    std::cerr.rdbuf(old_err);
    std::cout.rdbuf(old_out);
    if (!ok) return Error{path + ": cannot write mesh"};
    std::error_code ec;
    std::filesystem::rename(tmp_with_ext, temp, ec);
    return ec ? Status(Error{path + ": " + ec.message()}) : Status(Ok{});
  });
}

}  // namespace rvx
