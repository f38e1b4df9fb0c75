#include "io/mesh_parsers.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <unordered_map>
#include <vector>

#include "io/polygon_triangulation.h"

namespace rvx {
namespace {

using std::string_view;

std::string str(string_view s) { return std::string(s.substr(0, 40)); }
std::string num(std::uint64_t v) { return std::to_string(v); }
// A number read from a file, for a message: whole numbers as integers, anything else (1e22, 0.5)
// as written by %g; no conversion that could overflow.
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string((long long)v);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Numbers as a mesh file writes them: decimal only (no hex, no leading '+' beyond one).
bool parse_double(string_view t, double& out) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parse_int(string_view t, long long& out) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

void split(string_view line, std::vector<string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t b = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
}

// Lines of a text format with '#' comments removed; blank lines skipped when asked.
class Lines {
 public:
  explicit Lines(string_view s, bool comments) : s_(s), comments_(comments) {}
  bool next(string_view& line, bool skip_blank = true) {
    while (pos_ < s_.size()) {
      const std::size_t end = std::min(s_.find('\n', pos_), s_.size());
      line = s_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++number_;
      if (comments_)
        if (const auto h = line.find('#'); h != string_view::npos) line = line.substr(0, h);
      if (!skip_blank) return true;
      for (char c : line)
        if (!is_space(c)) return true;
    }
    return false;
  }
  std::size_t number() const { return number_; }
  std::size_t offset() const { return std::min(pos_, s_.size()); }
  std::size_t remaining() const { return s_.size() - offset(); }

 private:
  string_view s_;
  bool comments_;
  std::size_t pos_ = 0, number_ = 0;
};

// Coordinates must be finite in float, the renderer's precision (1e300 is not).
bool finite_float(double v) { return std::isfinite(v) && std::abs(v) <= double(std::numeric_limits<float>::max()); }

struct Builder {
  TriangleMesh mesh;
  std::vector<unsigned> poly;

  std::string vertex(double x, double y, double z) {
    if (!finite_float(x) || !finite_float(y) || !finite_float(z))
      return "vertex " + num(mesh.vertices.size()) + " has a non-finite coordinate";
    mesh.vertices.push_back({float(x), float(y), float(z)});
    return {};
  }
  // `poly` holds the face's vertex indices, already checked against the vertex count.
  std::string face(std::size_t face_no) {
    if (auto why = triangulate_polygon(mesh.vertices, poly, mesh.triangles); !why.empty())
      return "face " + num(face_no) + ": " + why;
    return {};
  }
};

Result<TriangleMesh> finish(Builder& b) {
  if (b.mesh.triangles.empty()) return Error{"file holds no faces"};
  return std::move(b.mesh);
}

// ---- OFF -------------------------------------------------------------------------------------

struct OffKind {
  bool texture = false, colour = false, normal = false, homogeneous = false, ndim = false, binary = false;
};

std::optional<OffKind> off_keyword(string_view kw) {
  OffKind k;
  if (kw.starts_with("ST")) k.texture = true, kw.remove_prefix(2);
  if (kw.starts_with("C")) k.colour = true, kw.remove_prefix(1);
  if (kw.starts_with("N")) k.normal = true, kw.remove_prefix(1);
  if (kw.starts_with("4")) k.homogeneous = true, kw.remove_prefix(1);
  if (kw.starts_with("n")) k.ndim = true, kw.remove_prefix(1);
  if (kw != "OFF") return std::nullopt;
  return k;
}

std::uint32_t be32(const unsigned char* p) {
  return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | std::uint32_t(p[3]);
}

Result<TriangleMesh> parse_off_binary(string_view data, const OffKind& kind, int dim) {
  // Geomview's binary OFF: big-endian int32 counts, float32 vertices, faces as
  // n, n indices, number of colour components, the components.
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  std::size_t pos = 0;
  const std::size_t size = data.size();
  auto int32 = [&](long long& v) {
    if (size - pos < 4) return false;
    v = std::int32_t(be32(p + pos));
    pos += 4;
    return true;
  };
  auto float32 = [&](double& v) {
    if (size - pos < 4) return false;
    v = double(std::bit_cast<float>(be32(p + pos)));
    pos += 4;
    return true;
  };
  long long nv = 0, nf = 0, ne = 0;
  if (!int32(nv) || !int32(nf) || !int32(ne)) return Error{"binary OFF ends inside its counts"};
  if (nv < 0 || nf < 0) return Error{"binary OFF header has a negative count (" + std::to_string(nv) + " vertices, " +
                                     std::to_string(nf) + " faces)"};
  const std::size_t per_vertex = std::size_t(dim) + (kind.normal ? 3 : 0) + (kind.colour ? 4 : 0) + (kind.texture ? 2 : 0);
  const std::uint64_t need = std::uint64_t(nv) * per_vertex * 4 + std::uint64_t(nf) * 20;
  if (need > size - pos)
    return Error{"binary OFF header claims " + num(std::uint64_t(nv)) + " vertices and " + num(std::uint64_t(nf)) +
                 " faces, more than the " + num(size - pos) + " bytes that follow"};
  Builder b;
  b.mesh.vertices.reserve(std::size_t(nv));
  for (long long k = 0; k < nv; ++k) {
    double c[4] = {0, 0, 0, 1}, skip;
    for (int a = 0; a < dim; ++a) float32(c[a]);
    for (std::size_t e = std::size_t(dim); e < per_vertex; ++e) float32(skip);
    if (kind.homogeneous) {
      if (!std::isfinite(c[3]) || c[3] == 0.0) return Error{"vertex " + std::to_string(k) + " has homogeneous w = 0"};
      c[0] /= c[3], c[1] /= c[3], c[2] /= c[3];
    }
    if (auto why = b.vertex(c[0], c[1], c[2]); !why.empty()) return Error{why};
  }
  for (long long f = 0; f < nf; ++f) {
    long long n = 0, idx = 0, colours = 0;
    if (!int32(n)) return Error{"file ends after " + std::to_string(f) + " of its " + std::to_string(nf) + " faces"};
    if (n < 3) return Error{"face " + std::to_string(f) + " has a vertex count of " + std::to_string(n) + " (at least 3 needed)"};
    if (std::uint64_t(n) * 4 > size - pos)
      return Error{"face " + std::to_string(f) + " claims " + std::to_string(n) + " vertices, more than the file holds"};
    b.poly.clear();
    for (long long i = 0; i < n; ++i) {
      int32(idx);
      if (idx < 0 || idx >= nv)
        return Error{"face " + std::to_string(f) + " refers to vertex " + std::to_string(idx) + " but the file has " +
                     std::to_string(nv) + " vertices"};
      b.poly.push_back(unsigned(idx));
    }
    if (!int32(colours) || colours < 0 || colours > 4)
      return Error{"face " + std::to_string(f) + " has an invalid colour component count"};
    for (long long c = 0; c < colours; ++c) {
      double skip;
      if (!float32(skip)) return Error{"file ends inside face " + std::to_string(f)};
    }
    if (auto why = b.face(std::size_t(f)); !why.empty()) return Error{why};
  }
  return finish(b);
}

Result<TriangleMesh> parse_off(string_view s) {
  Lines lines(s, true);
  string_view line;
  std::vector<string_view> tok;
  if (!lines.next(line)) return Error{"not an OFF file (no header)"};
  split(line, tok);
  const auto kind = off_keyword(tok[0]);
  if (!kind) return Error{"not an OFF file (first word '" + str(tok[0]) + "', expected OFF, COFF, NOFF, 4OFF, ...)"};
  // The counts may follow the keyword on its line or come on the next lines.
  std::vector<string_view> counts(tok.begin() + 1, tok.end());
  const bool binary = !counts.empty() && counts[0] == "BINARY";
  if (binary) counts.erase(counts.begin());
  int dim = kind->homogeneous ? 4 : 3;
  if (binary) {
    if (kind->ndim) return Error{"binary nOFF is not supported"};
    return parse_off_binary(s.substr(lines.offset()), *kind, dim);
  }
  const std::size_t needed = kind->ndim ? 4 : 3;
  for (int extra = 0; counts.size() < needed && extra < 3 && lines.next(line); ++extra) {
    split(line, tok);
    counts.insert(counts.end(), tok.begin(), tok.end());
  }
  long long c[4] = {0, 0, 0, 0};
  if (counts.size() < needed - 1 || counts.size() > needed)
    return Error{"OFF header must give the vertex, face and edge counts"};
  for (std::size_t i = 0; i < counts.size(); ++i)
    if (!parse_int(counts[i], c[i]) || c[i] < 0)
      return Error{"OFF header count '" + str(counts[i]) + "' is not a non-negative integer"};
  if (kind->ndim) {
    if (c[0] != 3) return Error{"nOFF dimension " + std::to_string(c[0]) + " (only 3 is supported)"};
    std::copy(c + 1, c + 4, c);
  }
  const std::uint64_t nv = std::uint64_t(c[0]), nf = std::uint64_t(c[1]);
  // Each vertex line holds at least "0 0 0" and each face "3 0 1 2": the counts must fit.
  const std::uint64_t left = lines.remaining() + 2;
  if (nv >= (1ull << 32) || nf >= (1ull << 32) || nv * 6 + nf * 8 > left)
    return Error{"OFF header claims " + num(nv) + " vertices and " + num(nf) + " faces, more than the " +
                 num(lines.remaining()) + " bytes that follow"};
  Builder b;
  b.mesh.vertices.reserve(nv);
  for (std::uint64_t k = 0; k < nv; ++k) {
    if (!lines.next(line)) return Error{"file ends after " + num(k) + " of its " + num(nv) + " vertices"};
    split(line, tok);
    double v[4] = {0, 0, 0, 1};
    if (tok.size() < std::size_t(dim))
      return Error{"line " + num(lines.number()) + ": vertex " + num(k) + " has " + num(tok.size()) + " values, " +
                   std::to_string(dim) + " needed"};
    for (std::size_t i = 0; i < tok.size(); ++i) {
      double x;
      if (!parse_double(tok[i], x))
        return Error{"line " + num(lines.number()) + ": vertex " + num(k) + ": '" + str(tok[i]) + "' is not a number"};
      if (i < 4) v[i] = x;
    }
    if (kind->homogeneous) {
      if (!std::isfinite(v[3]) || v[3] == 0.0) return Error{"vertex " + num(k) + " has homogeneous w = 0"};
      v[0] /= v[3], v[1] /= v[3], v[2] /= v[3];
    }
    if (auto why = b.vertex(v[0], v[1], v[2]); !why.empty()) return Error{"line " + num(lines.number()) + ": " + why};
  }
  for (std::uint64_t f = 0; f < nf; ++f) {
    if (!lines.next(line)) return Error{"file ends after " + num(f) + " of its " + num(nf) + " faces"};
    split(line, tok);
    const std::string at = "line " + num(lines.number()) + ": face " + num(f);
    long long n = 0;
    if (!parse_int(tok[0], n)) return Error{at + ": '" + str(tok[0]) + "' is not a vertex count"};
    if (n < 3) return Error{at + " has a vertex count of " + std::to_string(n) + " (at least 3 needed)"};
    if (std::uint64_t(n) >= tok.size())
      return Error{at + " lists " + num(tok.size() - 1) + " values for its " + std::to_string(n) + " vertex indices"};
    b.poly.clear();
    for (long long i = 1; i <= n; ++i) {
      long long idx;
      if (!parse_int(tok[std::size_t(i)], idx)) return Error{at + ": '" + str(tok[std::size_t(i)]) + "' is not a vertex index"};
      if (idx < 0 || std::uint64_t(idx) >= nv)
        return Error{at + " refers to vertex " + std::to_string(idx) + " but the file has " + num(nv) + " vertices"};
      b.poly.push_back(unsigned(idx));
    }
    // What follows the indices is the face's colour: a colour-map index, RGB or RGBA.
    const std::size_t extra = tok.size() - 1 - std::size_t(n);
    if (extra == 2 || extra > 4)
      return Error{at + " has " + num(extra) + " values after its " + std::to_string(n) +
                   " vertex indices (a colour is 1, 3 or 4 values)"};
    for (std::size_t i = std::size_t(n) + 1; i < tok.size(); ++i) {
      double x;
      if (!parse_double(tok[i], x)) return Error{at + ": colour value '" + str(tok[i]) + "' is not a number"};
    }
    if (auto why = b.face(f); !why.empty()) return Error{"line " + num(lines.number()) + ": " + why};
  }
  return finish(b);
}

// ---- PLY -------------------------------------------------------------------------------------

struct PlyType {
  int size = 0;
  bool is_float = false, is_signed = false;
};

std::optional<PlyType> ply_type(string_view t) {
  if (t == "char" || t == "int8") return PlyType{1, false, true};
  if (t == "uchar" || t == "uint8") return PlyType{1, false, false};
  if (t == "short" || t == "int16") return PlyType{2, false, true};
  if (t == "ushort" || t == "uint16") return PlyType{2, false, false};
  if (t == "int" || t == "int32") return PlyType{4, false, true};
  if (t == "uint" || t == "uint32") return PlyType{4, false, false};
  if (t == "float" || t == "float32") return PlyType{4, true, true};
  if (t == "double" || t == "float64") return PlyType{8, true, true};
  return std::nullopt;
}

struct PlyProperty {
  std::string name;
  PlyType type;
  bool list = false;
  PlyType count_type;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { ascii, little, big };

// Values of the data section, in file order, as doubles (exact for every PLY integer type).
class PlySource {
 public:
  PlySource(string_view data, PlyFormat format) : d_(data), format_(format) {}
  bool read(const PlyType& t, double& v) {
    if (format_ == PlyFormat::ascii) {
      while (pos_ < d_.size() && is_space(d_[pos_])) ++pos_;
      const std::size_t b = pos_;
      while (pos_ < d_.size() && !is_space(d_[pos_])) ++pos_;
      if (pos_ == b) return false;
      token_ = d_.substr(b, pos_ - b);
      if (!parse_double(token_, v)) return bad_token_ = true, false;
      return true;
    }
    if (d_.size() - pos_ < std::size_t(t.size)) return false;
    unsigned char b[8];
    std::memcpy(b, d_.data() + pos_, std::size_t(t.size));
    pos_ += std::size_t(t.size);
    if ((format_ == PlyFormat::big) == (std::endian::native == std::endian::little)) std::reverse(b, b + t.size);
    switch (t.size) {
      case 1: v = t.is_signed ? double(std::int8_t(b[0])) : double(b[0]); break;
      case 2: {
        std::uint16_t u;
        std::memcpy(&u, b, 2);
        v = t.is_signed ? double(std::int16_t(u)) : double(u);
        break;
      }
      case 4: {
        std::uint32_t u;
        std::memcpy(&u, b, 4);
        v = t.is_float ? double(std::bit_cast<float>(u)) : t.is_signed ? double(std::int32_t(u)) : double(u);
        break;
      }
      default: {
        double x;
        std::memcpy(&x, b, 8);
        v = x;
      }
    }
    return true;
  }
  std::string why_failed() const {
    return bad_token_ ? "'" + str(token_) + "' is not a number" : std::string("the file ends");
  }
  std::size_t remaining() const { return d_.size() - pos_; }
  bool ascii() const { return format_ == PlyFormat::ascii; }

 private:
  string_view d_;
  PlyFormat format_;
  std::size_t pos_ = 0;
  string_view token_;
  bool bad_token_ = false;
};

Result<TriangleMesh> parse_ply(string_view s) {
  Lines lines(s, false);
  string_view line;
  std::vector<string_view> tok;
  if (!lines.next(line, false)) return Error{"not a PLY file (empty)"};
  split(line, tok);
  if (tok.size() != 1 || tok[0] != "ply") return Error{"not a PLY file (first line is not 'ply')"};
  std::optional<PlyFormat> format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (!ended && lines.next(line)) {
    split(line, tok);
    const string_view kw = tok[0];
    const std::string at = "PLY header line " + num(lines.number());
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "end_header") {
      ended = true;
    } else if (kw == "format") {
      if (tok.size() != 3) return Error{at + ": expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'"};
      if (tok[1] == "ascii") format = PlyFormat::ascii;
      else if (tok[1] == "binary_little_endian") format = PlyFormat::little;
      else if (tok[1] == "binary_big_endian") format = PlyFormat::big;
      else return Error{at + ": unknown format '" + str(tok[1]) + "'"};
      if (tok[2] != "1.0") return Error{at + ": unsupported PLY version '" + str(tok[2]) + "'"};
    } else if (kw == "element") {
      long long count = 0;
      if (tok.size() != 3 || !parse_int(tok[2], count) || count < 0)
        return Error{at + ": expected 'element <name> <count>' with a non-negative count"};
      elements.push_back({std::string(tok[1]), std::uint64_t(count), {}});
    } else if (kw == "property") {
      if (elements.empty()) return Error{at + ": property before any element"};
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list") {
        const auto ct = ply_type(tok[2]), it = ply_type(tok[3]);
        if (!ct || !it || ct->is_float) return Error{at + ": bad list types '" + str(tok[2]) + " " + str(tok[3]) + "'"};
        p = {std::string(tok[4]), *it, true, *ct};
      } else if (tok.size() == 3) {
        const auto t = ply_type(tok[1]);
        if (!t) return Error{at + ": unknown property type '" + str(tok[1]) + "'"};
        p = {std::string(tok[2]), *t, false, {}};
      } else {
        return Error{at + ": expected 'property <type> <name>' or 'property list <type> <type> <name>'"};
      }
      elements.back().properties.push_back(p);
    } else {
      return Error{at + ": unknown keyword '" + str(kw) + "'"};
    }
  }
  if (!ended) return Error{"PLY header has no end_header line"};
  if (!format) return Error{"PLY header has no format line"};
  const PlyElement* vertex_el = nullptr;
  const PlyElement* face_el = nullptr;
  int xyz[3] = {-1, -1, -1};
  int indices = -1;
  for (const auto& e : elements) {
    if (e.name == "vertex" && !vertex_el) {
      vertex_el = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        for (int a = 0; a < 3; ++a)
          if (!e.properties[i].list && e.properties[i].name == std::string(1, char('x' + a))) xyz[a] = int(i);
    }
    if (e.name == "face" && !face_el) {
      face_el = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].list && (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index"))
          indices = int(i);
    }
  }
  if (!vertex_el) return Error{"PLY header has no vertex element"};
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) return Error{"PLY vertex element lacks an x, y or z property"};
  if (!face_el || face_el->count == 0) return Error{"file holds no faces (a point cloud?)"};
  if (indices < 0) return Error{"PLY face element has no vertex_indices list"};
  const std::uint64_t nv = vertex_el->count;
  if (nv >= (1ull << 32)) return Error{"PLY header claims " + num(nv) + " vertices (at most 4294967295 supported)"};
  // The smallest each element can be: the counts must fit the bytes that follow.
  const std::uint64_t left = lines.remaining();
  std::uint64_t need = 0;
  for (const auto& e : elements) {
    std::uint64_t per = 0;
    for (const auto& p : e.properties)
      per += *format == PlyFormat::ascii ? 2 : std::uint64_t(p.list ? p.count_type.size : p.type.size);
    if (per == 0) return Error{"PLY element '" + str(e.name) + "' has no properties"};
    if (e.count > left / per || need + e.count * per > left + 1)
      return Error{"PLY header claims " + num(e.count) + " " + str(e.name) + " elements, more than the " + num(left) +
                   " bytes that follow"};
    need += e.count * per;
  }
  PlySource src(s.substr(lines.offset()), *format);
  Builder b;
  b.mesh.vertices.reserve(nv);
  std::uint64_t face_no = 0;
  for (const auto& e : elements) {
    const bool is_vertex = &e == vertex_el, is_face = &e == face_el;
    for (std::uint64_t k = 0; k < e.count; ++k) {
      double c[3] = {0, 0, 0};
      for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
        const auto& p = e.properties[pi];
        const std::string where = str(e.name) + " " + num(k);
        double v;
        if (!p.list) {
          if (!src.read(p.type, v)) return Error{where + ": " + src.why_failed() + " in property " + str(p.name)};
          if (is_vertex)
            for (int a = 0; a < 3; ++a)
              if (int(pi) == xyz[a]) c[a] = v;
          continue;
        }
        double count;
        if (!src.read(p.count_type, count)) return Error{where + ": " + src.why_failed() + " in list " + str(p.name)};
        if (!(count >= 0) || count != std::floor(count))
          return Error{where + ": list " + str(p.name) + " has an invalid length"};
        const std::uint64_t per = src.ascii() ? 2 : std::uint64_t(p.type.size);
        if (count > double(src.remaining() / per + 1))
          return Error{where + ": list " + str(p.name) + " claims " + num(count) +
                       " entries, more than the file holds"};
        const bool face_list = is_face && int(pi) == indices;
        if (face_list) {
          if (count < 3)
            return Error{"face " + num(k) + " has " + num(std::uint64_t(count)) + " vertices (at least 3 needed)"};
          b.poly.clear();
        }
        for (std::uint64_t i = 0; i < std::uint64_t(count); ++i) {
          if (!src.read(p.type, v)) return Error{where + ": " + src.why_failed() + " in list " + str(p.name)};
          if (face_list) {
            if (!(v >= 0) || v >= double(nv) || v != std::floor(v))
              return Error{"face " + num(k) + " refers to vertex " + num(v) +
                           " but the file has " + num(nv) + " vertices"};
            b.poly.push_back(unsigned(v));
          }
        }
        if (face_list)
          if (auto why = b.face(face_no++); !why.empty()) return Error{why};
      }
      if (is_vertex)
        if (auto why = b.vertex(c[0], c[1], c[2]); !why.empty()) return Error{why};
    }
  }
  return finish(b);
}

// ---- OBJ -------------------------------------------------------------------------------------

Result<TriangleMesh> parse_obj(string_view s) {
  Lines lines(s, true);
  string_view raw;
  std::vector<string_view> tok;
  Builder b;
  // Faces are kept until the end: OBJ may refer to vertices defined later.
  std::vector<long long> refs;
  std::vector<std::size_t> face_start, face_line;
  std::string joined;
  while (lines.next(raw)) {
    string_view line = raw;
    // A trailing backslash continues the statement on the next line.
    if (line.find_last_not_of(" \t\r") != string_view::npos && line[line.find_last_not_of(" \t\r")] == '\\') {
      joined.clear();
      while (true) {
        const auto last = line.find_last_not_of(" \t\r");
        if (last == string_view::npos || line[last] != '\\') {
          joined.append(line);
          break;
        }
        joined.append(line.substr(0, last)).push_back(' ');
        if (!lines.next(line, false)) break;
      }
      line = joined;
    }
    split(line, tok);
    if (tok.empty()) continue;
    const string_view kw = tok[0];
    const std::string at = "line " + num(lines.number());
    if (kw == "v") {
      if (tok.size() < 4) return Error{at + ": vertex " + num(b.mesh.vertices.size()) + " has fewer than 3 coordinates"};
      double c[3];
      for (std::size_t i = 1; i < tok.size(); ++i) {
        double x;
        if (!parse_double(tok[i], x)) return Error{at + ": '" + str(tok[i]) + "' is not a number"};
        if (i <= 3) c[i - 1] = x;
      }
      if (b.mesh.vertices.size() >= 0xffffffffu) return Error{at + ": too many vertices"};
      if (auto why = b.vertex(c[0], c[1], c[2]); !why.empty()) return Error{at + ": " + why};
    } else if (kw == "f") {
      const std::size_t f = face_start.size();
      if (tok.size() < 4) return Error{at + ": face " + num(f) + " has fewer than 3 vertices"};
      face_start.push_back(refs.size());
      face_line.push_back(lines.number());
      for (std::size_t i = 1; i < tok.size(); ++i) {
        long long idx = 0;
        const string_view v = tok[i].substr(0, tok[i].find('/'));
        if (!parse_int(v, idx) || idx == 0)
          return Error{at + ": face " + num(f) + ": '" + str(tok[i]) + "' is not a vertex reference"};
        // Negative: relative to the vertices read so far (-1 is the last).
        const long long resolved = idx < 0 ? (long long)b.mesh.vertices.size() + idx : idx - 1;
        if (resolved < 0)
          return Error{at + ": face " + num(f) + " refers to vertex " + std::to_string(idx) + " but only " +
                       num(b.mesh.vertices.size()) + " vertices precede it"};
        refs.push_back(resolved);
      }
    } else if (kw == "cstype" || kw == "curv" || kw == "curv2" || kw == "surf") {
      return Error{at + ": free-form geometry ('" + str(kw) + "') is not supported"};
    }
    // vt, vn, vp, l, p, g, o, s, usemtl, mtllib and the rest carry no faces.
  }
  const std::size_t nv = b.mesh.vertices.size();
  for (std::size_t f = 0; f < face_start.size(); ++f) {
    const std::size_t end = f + 1 < face_start.size() ? face_start[f + 1] : refs.size();
    b.poly.clear();
    for (std::size_t r = face_start[f]; r < end; ++r) {
      if (std::uint64_t(refs[r]) >= nv)
        return Error{"line " + num(face_line[f]) + ": face " + num(f) + " refers to vertex " + std::to_string(refs[r] + 1) +
                     " but the file has " + num(nv) + " vertices"};
      b.poly.push_back(unsigned(refs[r]));
    }
    if (auto why = b.face(f); !why.empty()) return Error{"line " + num(face_line[f]) + ": " + why};
  }
  return finish(b);
}

// ---- STL -------------------------------------------------------------------------------------

// Triangle soup to indexed mesh: bitwise-identical positions become one vertex (-0 as +0).
struct VertexMerger {
  std::unordered_map<std::uint64_t, std::vector<unsigned>> buckets;
  unsigned add(Builder& b, const glm::vec3& p) {
    glm::vec3 q = p + glm::vec3(0.0f);  // -0 -> +0
    std::uint32_t bits[3];
    std::memcpy(bits, &q, 12);
    const std::uint64_t h = (std::uint64_t(bits[0]) * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t(bits[1]) << 21) ^
                            (std::uint64_t(bits[2]) * 0xC2B2AE3D27D4EB4Full);
    auto& bucket = buckets[h];
    for (unsigned i : bucket)
      if (b.mesh.vertices[i] == q) return i;
    bucket.push_back(unsigned(b.mesh.vertices.size()));
    b.mesh.vertices.push_back(q);
    return bucket.back();
  }
};

Result<TriangleMesh> parse_stl(string_view s) {
  const std::size_t size = s.size();
  std::uint64_t count = 0;
  if (size >= 84) {
    std::uint32_t c;
    std::memcpy(&c, s.data() + 80, 4);
    count = c;
  }
  const bool exact_binary = size >= 84 && 84 + 50 * count == size;
  std::size_t lead = 0;
  while (lead < size && is_space(s[lead])) ++lead;
  bool text = s.substr(lead).starts_with("solid");
  for (std::size_t i = 0; text && i < std::min<std::size_t>(size, 1024); ++i)
    text = !(static_cast<unsigned char>(s[i]) < 9 || (s[i] > 13 && s[i] < 32));
  Builder b;
  VertexMerger merge;
  if (exact_binary || !text) {
    if (size < 84) return Error{"file is too short for an STL file (" + num(size) + " bytes)"};
    if (!exact_binary)
      return Error{"binary STL header says " + num(count) + " triangles (" + num(84 + 50 * count) +
                   " bytes) but the file has " + num(size) + " bytes"};
    if (count == 0) return Error{"file holds no faces (binary STL with 0 triangles)"};
    b.mesh.triangles.reserve(count);
    for (std::uint64_t t = 0; t < count; ++t) {
      float v[9];
      std::memcpy(v, s.data() + 84 + 50 * t + 12, 36);
      glm::uvec3 tri;
      for (int c = 0; c < 3; ++c) {
        for (int a = 0; a < 3; ++a)
          if (!std::isfinite(v[3 * c + a])) return Error{"triangle " + num(t) + " has a non-finite vertex coordinate"};
        tri[c] = merge.add(b, {v[3 * c], v[3 * c + 1], v[3 * c + 2]});
      }
      b.mesh.triangles.push_back(tri);
    }
    return finish(b);
  }
  // ASCII: solid name / facet normal n n n / outer loop / vertex x y z (x3) / endloop / endfacet
  // ... endsolid name; several solids may follow one another.
  Lines lines(s, false);
  string_view line;
  std::vector<string_view> tok;
  enum { outside, in_solid, in_facet, in_loop, after_loop } state = outside;
  int vertices = 0;
  glm::vec3 tri[3];
  std::uint64_t facets = 0;
  bool closed = false;
  while (lines.next(line)) {
    split(line, tok);
    const string_view kw = tok[0];
    const std::string at = "line " + num(lines.number());
    auto expect = [&](const char* what) { return Error{at + ": expected " + what + ", found '" + str(kw) + "'"}; };
    switch (state) {
      case outside:
        if (kw != "solid") return expect("'solid'");
        state = in_solid;
        closed = false;
        break;
      case in_solid:
        if (kw == "endsolid") {
          state = outside;
          closed = true;
        } else if (kw == "facet") {
          state = in_facet;
        } else {
          return expect("'facet' or 'endsolid'");
        }
        break;
      case in_facet:
        if (kw != "outer" || tok.size() != 2 || tok[1] != "loop") return expect("'outer loop'");
        state = in_loop;
        vertices = 0;
        break;
      case in_loop:
        if (kw == "endloop") {
          if (vertices != 3) return Error{at + ": facet " + num(facets) + " has " + std::to_string(vertices) + " vertices, not 3"};
          state = after_loop;
          break;
        }
        if (kw != "vertex" || tok.size() != 4) return expect("'vertex x y z'");
        if (vertices == 3) return Error{at + ": facet " + num(facets) + " has more than 3 vertices"};
        {
          double c[3];
          for (int a = 0; a < 3; ++a)
            if (!parse_double(tok[std::size_t(a + 1)], c[a]))
              return Error{at + ": '" + str(tok[std::size_t(a + 1)]) + "' is not a number"};
          for (int a = 0; a < 3; ++a)
            if (!finite_float(c[a])) return Error{at + ": facet " + num(facets) + " has a non-finite vertex coordinate"};
          tri[vertices++] = glm::vec3(float(c[0]), float(c[1]), float(c[2]));
        }
        break;
      case after_loop:
        if (kw != "endfacet") return expect("'endfacet'");
        {
          glm::uvec3 t;
          for (int c = 0; c < 3; ++c) t[c] = merge.add(b, tri[c]);
          b.mesh.triangles.push_back(t);
        }
        ++facets;
        state = in_solid;
        break;
    }
  }
  if (!closed || state != outside)
    return Error{"file ends without 'endsolid' after " + num(facets) + " facets (truncated?)"};
  return finish(b);
}

}  // namespace

Result<TriangleMesh> parse_mesh(string_view bytes, const std::string& ext) {
  if (ext == "off") return parse_off(bytes);
  if (ext == "ply") return parse_ply(bytes);
  if (ext == "obj") return parse_obj(bytes);
  if (ext == "stl") return parse_stl(bytes);
  return Error{"unsupported mesh format '." + ext + "'"};
}

}  // namespace rvx
