#include "io/metaimage_header.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

namespace rvx {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string_view::npos ? std::string() : std::string(s.substr(b, e - b + 1));
}

bool numbers(const std::string& v, std::vector<double>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < v.size()) {
    while (i < v.size() && (v[i] == ' ' || v[i] == '\t')) ++i;
    if (i == v.size()) break;
    std::size_t j = i;
    while (j < v.size() && v[j] != ' ' && v[j] != '\t') ++j;
    double x;
    const char* b = v.data() + i + (v[i] == '+' ? 1 : 0);
    const auto r = std::from_chars(b, v.data() + j, x, std::chars_format::general);
    if (r.ec != std::errc() || r.ptr != v.data() + j) return false;
    out.push_back(x);
    i = j;
  }
  return true;
}

bool boolean(const std::string& v, bool& out) {
  if (v == "True" || v == "true" || v == "TRUE" || v == "1") return out = true, true;
  if (v == "False" || v == "false" || v == "FALSE" || v == "0") return out = false, true;
  return false;
}

}  // namespace

Result<MetaImageHeader> parse_metaimage_header(std::string_view text, const std::string& path) {
  std::map<std::string, std::string> fields;
  std::size_t pos = 0;
  bool ended = false;
  MetaImageHeader h;
  for (int line_no = 1; pos < text.size() && !ended; ++line_no) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = std::min(end + 1, text.size());
    if (trim(line).empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string_view::npos)
      return Error{"MetaImage header line " + std::to_string(line_no) + " is not 'Key = Value'"};
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    for (unsigned char c : key)
      if (c < 32 || c > 126) return Error{"MetaImage header line " + std::to_string(line_no) + " is not text"};
    fields[key] = value;
    if (key == "ElementDataFile") {
      ended = true;
      h.data_offset = pos;
      // The LOCAL data follow the newline, which may be the last byte read.
      if (end == text.size()) h.data_offset = text.size();
    }
  }
  if (!ended) return Error{"not a MetaImage header (no ElementDataFile line in the first " + std::to_string(text.size()) + " bytes)"};
  auto get = [&](const char* k) -> const std::string* {
    auto it = fields.find(k);
    return it == fields.end() ? nullptr : &it->second;
  };
  std::vector<double> v;
  if (auto* o = get("ObjectType"); o && *o != "Image") return Error{"MetaImage ObjectType '" + *o + "' is not an Image"};
  const std::string* nd = get("NDims");
  if (!nd || !numbers(*nd, v) || v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < 2 || v[0] > 4)
    return Error{"MetaImage NDims must be 2, 3 or 4" + (nd ? " (found '" + *nd + "')" : std::string(" (missing)"))};
  h.ndims = int(v[0]);
  const std::string* ds = get("DimSize");
  if (!ds || !numbers(*ds, v) || int(v.size()) != h.ndims)
    return Error{"MetaImage DimSize must hold " + std::to_string(h.ndims) + " sizes" + (ds ? " (found '" + *ds + "')" : std::string(" (missing)"))};
  h.voxels = 1;
  for (int d = 0; d < h.ndims; ++d) {
    if (!(v[std::size_t(d)] >= 1) || v[std::size_t(d)] != std::floor(v[std::size_t(d)]) || v[std::size_t(d)] > double(1 << 30))
      return Error{"MetaImage DimSize '" + *ds + "' is not a list of positive sizes"};
    h.dims[d] = std::int64_t(v[std::size_t(d)]);
    if (h.voxels > (1ull << 40) / std::uint64_t(h.dims[d])) return Error{"MetaImage DimSize '" + *ds + "' is an absurd image size"};
    h.voxels *= std::uint64_t(h.dims[d]);
  }
  if (h.ndims == 4 && h.dims[3] != 1) return Error{"4D images (time series) are not supported (DimSize '" + *ds + "')"};
  if (auto* ch = get("ElementNumberOfChannels"); ch && *ch != "1")
    return Error{"expected scalar voxels, ElementNumberOfChannels is " + *ch};
  const std::string* et = get("ElementType");
  if (!et) return Error{"MetaImage ElementType is missing"};
  static const std::map<std::string, std::pair<MetaElement, int>> kTypes = {
      {"MET_UCHAR", {MetaElement::u8, 1}},        {"MET_CHAR", {MetaElement::i8, 1}},
      {"MET_USHORT", {MetaElement::u16, 2}},      {"MET_SHORT", {MetaElement::i16, 2}},
      {"MET_UINT", {MetaElement::u32, 4}},        {"MET_INT", {MetaElement::i32, 4}},
      {"MET_ULONG", {MetaElement::u32, 4}},       {"MET_LONG", {MetaElement::i32, 4}},
      {"MET_ULONG_LONG", {MetaElement::u64, 8}},  {"MET_LONG_LONG", {MetaElement::i64, 8}},
      {"MET_FLOAT", {MetaElement::f32, 4}},       {"MET_DOUBLE", {MetaElement::f64, 8}}};
  const auto type = kTypes.find(*et);
  if (type == kTypes.end()) return Error{"MetaImage ElementType '" + *et + "' is not a supported scalar type"};
  h.element = type->second.first;
  h.element_bytes = type->second.second;
  h.data_bytes = h.voxels * std::uint64_t(h.element_bytes);
  auto vector_field = [&](std::initializer_list<const char*> names, std::size_t count, bool positive) -> std::string {
    for (const char* k : names)
      if (const std::string* s = get(k)) {
        if (!numbers(*s, v) || v.size() != count)
          return std::string("MetaImage ") + k + " must hold " + std::to_string(count) + " numbers (found '" + *s + "')";
        for (double x : v)
          if (!std::isfinite(x) || std::abs(x) > 1e9 || (positive && !(x > 0)))
            return std::string("MetaImage ") + k + " '" + *s + "' holds an invalid value";
      }
    return {};
  };
  const std::size_t n = std::size_t(h.ndims);
  if (auto why = vector_field({"ElementSpacing", "ElementSize"}, n, true); !why.empty()) return Error{why};
  if (auto why = vector_field({"Offset", "Position", "Origin", "CenterOfRotation"}, n, false); !why.empty()) return Error{why};
  if (auto why = vector_field({"TransformMatrix", "Rotation", "Orientation"}, n * n, false); !why.empty()) return Error{why};
  for (const char* k : {"TransformMatrix", "Rotation", "Orientation"})
    if (const std::string* s = get(k)) {
      numbers(*s, v);
      double det = n == 2 ? v[0] * v[3] - v[1] * v[2]
                          : v[0] * (v[n + 1] * v[2 * n + 2] - v[n + 2] * v[2 * n + 1]) -
                                v[1] * (v[n] * v[2 * n + 2] - v[n + 2] * v[2 * n]) +
                                v[2] * (v[n] * v[2 * n + 1] - v[n + 1] * v[2 * n]);
      if (!(std::abs(det) > 1e-9)) return Error{std::string("MetaImage ") + k + " '" + *s + "' is singular"};
    }
  bool flag = false;
  if (auto* b = get("BinaryData"); b && (!boolean(*b, flag) || !flag))
    return Error{"MetaImage BinaryData is '" + *b + "': only binary voxel data are supported"};
  for (const char* k : {"BinaryDataByteOrderMSB", "ElementByteOrderMSB"})
    if (auto* b = get(k)) {
      if (!boolean(*b, flag)) return Error{std::string("MetaImage ") + k + " '" + *b + "' is not True or False"};
      h.big_endian = flag;
    }
  if (auto* c = get("CompressedData")) {
    if (!boolean(*c, flag)) return Error{"MetaImage CompressedData '" + *c + "' is not True or False"};
    h.compressed = flag;
  }
  if (auto* c = get("CompressedDataSize")) {
    if (!numbers(*c, v) || v.size() != 1 || !(v[0] >= 1) || v[0] != std::floor(v[0]) || v[0] > 1e15)
      return Error{"MetaImage CompressedDataSize '" + *c + "' is not a size"};
    h.compressed_size = std::int64_t(v[0]);
  }
  if (auto* c = get("HeaderSize")) {
    if (!numbers(*c, v) || v.size() != 1 || !(v[0] >= -1) || v[0] != std::floor(v[0]) || v[0] > 1e15)
      return Error{"MetaImage HeaderSize '" + *c + "' is not a size"};
    h.header_size = std::int64_t(v[0]);
  }
  const std::string& file = fields["ElementDataFile"];
  if (file.empty()) return Error{"MetaImage ElementDataFile is empty"};
  if (file == "LOCAL") {
    h.data_file = "LOCAL";
  } else if (file == "LIST" || file.find('%') != std::string::npos || file.find(' ') != std::string::npos) {
    return Error{"MetaImage ElementDataFile '" + file + "' names several slice files, which is not supported"};
  } else {
    const std::filesystem::path p(file);
    h.data_file = p.is_absolute() ? file : (std::filesystem::path(path).parent_path() / p).string();
  }
  return h;
}

}  // namespace rvx
