#include "io/volume_io.h"

#include <itkImage.h>
#include <itkObject.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "io/atomic_file.h"
#include "io/file_types.h"
#include "io/dicom_series.h"
#include "io/input_file.h"
#include "io/metaimage_header.h"
#include "io/nifti_header.h"
#include "scene/huge_pages.h"
#include "scene/volume_bricks.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;

// ITK and MetaIO report on std::cerr/std::cout; while they run, their words are kept and folded
// into our one-line message instead of appearing before it.
class CaptureChatter {
 public:
  CaptureChatter() : lock_(mutex()), err_(std::cerr.rdbuf(buf_.rdbuf())), out_(std::cout.rdbuf(buf_.rdbuf())) {
    itk::Object::GlobalWarningDisplayOff();
  }
  ~CaptureChatter() {
    std::cerr.rdbuf(err_);
    std::cout.rdbuf(out_);
  }
  // The first line said, or empty.
  std::string first_line() const {
    std::string s = buf_.str();
    s.erase(0, s.find_first_not_of(" \n\t"));
    return s.substr(0, std::min(s.find('\n'), std::size_t(160)));
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::ostringstream buf_;
  std::streambuf* err_;
  std::streambuf* out_;
};

// Voxel bytes from a plain or gzip file (zlib reads both) or from a zlib stream in memory.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Bytes read into dst (fewer at the end of the data); -1 on a decoding error.
  virtual long long read(char* dst, std::size_t n) = 0;
  virtual std::string error() const = 0;
};

class GzSource final : public ByteSource {
 public:
  explicit GzSource(const std::string& path) : f_(gzopen(path.c_str(), "rb")) {
    if (f_) gzbuffer(f_, 1 << 17);
  }
  ~GzSource() override {
    if (f_) gzclose(f_);
  }
  bool ok() const { return f_ != nullptr; }
  long long read(char* dst, std::size_t n) override {
    long long total = 0;
    while (n > 0) {
      const unsigned chunk = unsigned(std::min<std::size_t>(n, 1u << 30));
      const int got = gzread(f_, dst, chunk);
      if (got < 0) return -1;
      if (got == 0) break;
      total += got, dst += got, n -= std::size_t(got);
    }
    return total;
  }
  bool skip(std::uint64_t n) {
    std::vector<char> tmp(1 << 16);
    while (n > 0) {
      const long long got = read(tmp.data(), std::size_t(std::min<std::uint64_t>(n, tmp.size())));
      if (got <= 0) return false;
      n -= std::uint64_t(got);
    }
    return true;
  }
  // After the voxels: a gzip stream must end cleanly (its CRC is checked only at its end).
  std::string check_end() {
    char c;
    if (gzread(f_, &c, 1) < 0) return error();
    return {};
  }
  std::string error() const override {
    int code = 0;
    const char* msg = gzerror(f_, &code);
    return std::string("corrupt compressed data (") + (msg && *msg ? msg : "zlib error") + ")";
  }

 private:
  gzFile f_;
};

class InflateSource final : public ByteSource {
 public:
  explicit InflateSource(std::string compressed) : in_(std::move(compressed)) {
    z_.next_in = reinterpret_cast<Bytef*>(in_.data());
    z_.avail_in = uInt(std::min<std::size_t>(in_.size(), 1u << 30));
    ok_ = inflateInit(&z_) == Z_OK;
  }
  ~InflateSource() override { inflateEnd(&z_); }
  long long read(char* dst, std::size_t n) override {
    if (!ok_) return -1;
    long long total = 0;
    while (n > 0 && !done_) {
      z_.next_out = reinterpret_cast<Bytef*>(dst);
      z_.avail_out = uInt(std::min<std::size_t>(n, 1u << 30));
      const uInt before = z_.avail_out;
      const int r = inflate(&z_, Z_NO_FLUSH);
      const std::size_t got = before - z_.avail_out;
      total += static_cast<long long>(got), dst += got, n -= got;
      if (r == Z_STREAM_END) done_ = true;
      else if (r == Z_BUF_ERROR && z_.avail_in == 0) break;  // input ends before the stream: truncated
      else if (r != Z_OK) {
        why_ = z_.msg ? z_.msg : "zlib error " + std::to_string(r);
        return -1;
      } else if (got == 0 && z_.avail_in == 0) {
        break;  // input exhausted before the stream's end: truncated
      }
    }
    return total;
  }
  std::string error() const override { return "corrupt compressed data (" + why_ + ")"; }

 private:
  std::string in_;
  z_stream z_{};
  bool ok_ = false, done_ = false;
  std::string why_ = "zlib error";
};

// The largest expansion deflate can achieve (258-byte matches in 2 bits, plus block overhead).
constexpr std::uint64_t kMaxDeflateRatio = 1032;

enum class Elem { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64 };

int elem_bytes(Elem e) {
  switch (e) {
    case Elem::u8: case Elem::i8: return 1;
    case Elem::u16: case Elem::i16: return 2;
    case Elem::u32: case Elem::i32: case Elem::f32: return 4;
    default: return 8;
  }
}

template <class S>
double load_elem(const char* p, bool swap) {
  char b[sizeof(S)];
  std::memcpy(b, p, sizeof(S));
  if (swap) std::reverse(b, b + sizeof(S));
  S v;
  std::memcpy(&v, b, sizeof(S));
  return double(v);
}

double decode(Elem e, const char* p, bool swap) {
  switch (e) {
    case Elem::u8: return double(static_cast<unsigned char>(*p));
    case Elem::i8: return double(static_cast<signed char>(*p));
    case Elem::u16: return load_elem<std::uint16_t>(p, swap);
    case Elem::i16: return load_elem<std::int16_t>(p, swap);
    case Elem::u32: return load_elem<std::uint32_t>(p, swap);
    case Elem::i32: return load_elem<std::int32_t>(p, swap);
    case Elem::u64: return load_elem<std::uint64_t>(p, swap);
    case Elem::i64: return load_elem<std::int64_t>(p, swap);
    case Elem::f32: return load_elem<float>(p, swap);
    case Elem::f64: return load_elem<double>(p, swap);
  }
  return 0.0;
}

struct RawLayout {
  Elem elem = Elem::u8;
  bool swap = false;
  std::uint64_t count = 0;
  glm::ivec3 dims{0};  // the grid, when count is its voxels: the bricks are built while reading
  double slope = 1.0, inter = 0.0;
  bool scaled = false;
};

// What a short read says: the bytes the file holds and the bytes the header needs.
using ShortMessage = std::function<std::string(std::uint64_t got_bytes)>;

// The voxels as read, and their brick ranges (null when the grid is not known).
struct ReadVoxels {
  VoxelStorage voxels;
  std::shared_ptr<const VolumeBricks> bricks;
};

// Reads the voxels chunk by chunk into their final buffer. The buffer is reserved, not filled,
// so a file shorter than its header claims touches only the memory its data fill. Non-finite
// values stay as they are (the renderer treats them as transparent; convert keeps them).
// Each slab of bricks is ranged as soon as its slices are in (VolumeBricksBuilder): they are
// still in cache, so the renderer's first frame need not stream the voxels from memory again.
template <class T>
Result<ReadVoxels> read_elements(ByteSource& src, const RawLayout& l, const ShortMessage& short_read) {
  const int eb = elem_bytes(l.elem);
  std::vector<T> out;
  reserve_advised(out, l.count);  // huge pages where offered (scene/huge_pages.h)
  const bool grid = l.count > 0 && std::uint64_t(l.dims.x) * std::uint64_t(l.dims.y) * std::uint64_t(l.dims.z) == l.count;
  std::optional<VolumeBricksBuilder<T>> bricks;
  if (grid) bricks.emplace(l.dims);
  std::vector<char> chunk(std::size_t(1 << 20) / std::size_t(eb) * std::size_t(eb));
  std::vector<T> converted;
  const bool same = !l.scaled && sizeof(T) == std::size_t(eb) &&
                    ((std::is_same_v<T, std::uint8_t> && l.elem == Elem::u8) ||
                     (std::is_same_v<T, std::int16_t> && l.elem == Elem::i16) ||
                     (std::is_same_v<T, std::uint16_t> && l.elem == Elem::u16) ||
                     (std::is_same_v<T, float> && l.elem == Elem::f32));
  std::uint64_t left = l.count;
  while (left > 0) {
    const std::size_t want = std::size_t(std::min<std::uint64_t>(left, chunk.size() / std::size_t(eb)));
    if (same && !l.swap) {
      // Read straight into the voxels' buffer: no staging copies (one chunk past the data at most
      // is touched).
      const std::size_t old = out.size();
      out.resize(old + want);
      const long long got = src.read(reinterpret_cast<char*>(out.data() + old), want * sizeof(T));
      if (got < 0) return Error{src.error()};
      const std::size_t n = std::size_t(got) / sizeof(T);
      out.resize(old + n);
      if (bricks) bricks->read_up_to(out.data(), out.size());
      left -= n;
      if (want != n || std::size_t(got) % sizeof(T)) return Error{short_read((l.count - left) * std::uint64_t(eb) + std::uint64_t(got) % std::uint64_t(eb))};
      continue;
    }
    const long long got = src.read(chunk.data(), want * std::size_t(eb));
    if (got < 0) return Error{src.error()};
    const std::size_t n = std::size_t(got) / std::size_t(eb);
    converted.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      double v = decode(l.elem, chunk.data() + i * std::size_t(eb), l.swap);
      if (l.scaled) v = v * l.slope + l.inter;
      if constexpr (std::is_floating_point_v<T>) {
        if (std::isfinite(v) && std::abs(v) > double(std::numeric_limits<float>::max()))
          return Error{"voxel value " + std::to_string(v) + " exceeds the float range"};
      }
      converted[i] = T(v);
    }
    out.insert(out.end(), converted.begin(), converted.end());
    if (bricks) bricks->read_up_to(out.data(), out.size());
    left -= n;
    if (want != n || std::size_t(got) % std::size_t(eb)) return Error{short_read((l.count - left) * std::uint64_t(eb) + std::uint64_t(got) % std::uint64_t(eb))};
  }
  ReadVoxels r;
  if (bricks) r.bricks = std::make_shared<const VolumeBricks>(bricks->finish(out));
  r.voxels = std::move(out);  // the same buffer the bricks name
  return r;
}

Result<ReadVoxels> read_voxels(ByteSource& src, const RawLayout& l, const ShortMessage& short_read) {
  if (l.scaled) return read_elements<float>(src, l, short_read);
  switch (l.elem) {
    case Elem::u8: return read_elements<std::uint8_t>(src, l, short_read);
    case Elem::i8: case Elem::i16: return read_elements<std::int16_t>(src, l, short_read);
    case Elem::u16: return read_elements<std::uint16_t>(src, l, short_read);
    default: return read_elements<float>(src, l, short_read);
  }
}

std::size_t output_bytes(const RawLayout& l) {
  if (l.scaled) return 4;
  switch (l.elem) {
    case Elem::u8: return 1;
    case Elem::i8: case Elem::i16: case Elem::u16: return 2;
    default: return 4;
  }
}

// The peak of a load: the voxels as read, and for float voxels also the copy in uint8, int16 or
// uint16 that store_in_smallest_exact_type fills beside them (at most 2 bytes a voxel) before the
// float buffer is freed.
std::uint64_t peak_bytes(const RawLayout& l) {
  const std::uint64_t out = output_bytes(l);
  return l.count * (out == 4 ? out + 2 : out);
}

// Geometry from ITK, which turns NIfTI's qform/sform (RAS) and MetaImage's TransformMatrix into
// LPS; only called on headers that passed our checks.
Result<VolumeGeometry> itk_geometry(const std::string& path) {
  CaptureChatter chatter;
  try {
    itk::ImageIOBase::Pointer io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::CommonEnums::IOFileMode::ReadMode);
    if (!io) return Error{"not a readable NIfTI/MetaImage file" + (chatter.first_line().empty() ? std::string() : " (" + chatter.first_line() + ")")};
    io->SetFileName(path);
    io->ReadImageInformation();
    const unsigned nd = io->GetNumberOfDimensions();
    VolumeGeometry g;
    g.dims = {1, 1, 1};
    for (unsigned a = 0; a < std::min(nd, 3u); ++a) {
      g.dims[int(a)] = int(io->GetDimensions(a));
      g.spacing_mm[int(a)] = io->GetSpacing(a);
      g.origin_mm[int(a)] = io->GetOrigin(a);
      const std::vector<double> axis = io->GetDirection(a);  // column a, in LPS
      for (unsigned b = 0; b < std::min<std::size_t>(axis.size(), 3); ++b) g.direction[int(a)][int(b)] = axis[b];
    }
    if (nd == 2) g.direction[2] = glm::cross(g.direction[0], g.direction[1]);
    return g;
  } catch (const itk::ExceptionObject& e) {
    return Error{"cannot read the header (" + std::string(e.GetDescription()) + ")"};
  }
}

std::string bytes_text(std::uint64_t b) { return std::to_string(b); }

Result<Volume> read_nifti(const std::string& path, bool gz) {
  std::string head(540, '\0');
  {
    GzSource src(path);
    if (!src.ok()) return Error{"cannot open file"};
    const long long n = src.read(head.data(), head.size());
    if (n < 0) return Error{src.error()};
    head.resize(std::size_t(n));
  }
  auto h = parse_nifti_header(head);
  if (!h) return Error{h.error()};
  if (!gz) {
    std::error_code ec;
    const std::uint64_t file_size = fs::file_size(path, ec);
    const std::uint64_t need = h->vox_offset + h->data_bytes;
    if (file_size < need)
      return Error{"file holds " + bytes_text(file_size) + " bytes but the header needs " + bytes_text(need) +
                   " (truncated or wrong dims)"};
  }
  if (gz) {
    // Deflate expands at most 1032:1, so a file that claims more voxel bytes than that cannot
    // hold them (a 6 MB .nii.gz claiming 6 GiB): refused before anything is reserved.
    std::error_code ec;
    const std::uint64_t compressed = fs::file_size(path, ec);
    const std::uint64_t need = h->vox_offset + h->data_bytes;
    if (!ec && need > compressed * kMaxDeflateRatio + 1024)
      return Error{"file of " + bytes_text(compressed) + " compressed bytes cannot hold the " + bytes_text(need) +
                   " bytes the header needs (truncated or wrong dims)"};
  }
  RawLayout l;
  static const std::map<int, Elem> kTypes = {{2, Elem::u8},    {256, Elem::i8},  {4, Elem::i16},   {512, Elem::u16},
                                             {8, Elem::i32},   {768, Elem::u32}, {1024, Elem::i64}, {1280, Elem::u64},
                                             {16, Elem::f32},  {64, Elem::f64}};
  l.elem = kTypes.at(h->datatype);
  l.swap = h->swapped;
  l.count = h->voxels;
  l.scaled = h->scaled();
  l.slope = h->scl_slope;
  l.inter = h->scl_inter;
  if (auto why = check_memory(peak_bytes(l), "the voxels"); !why.empty()) return Error{why};
  auto geometry = itk_geometry(path);
  if (!geometry) return Error{geometry.error()};
  l.dims = geometry->dims;
  GzSource src(path);
  if (!src.ok()) return Error{"cannot open file"};
  if (!src.skip(h->vox_offset)) {
    if (!gz) return Error{"file ends before its voxels (vox_offset " + bytes_text(h->vox_offset) + ")"};
    return Error{"file holds fewer uncompressed bytes than vox_offset " + bytes_text(h->vox_offset) + " (truncated)"};
  }
  const std::uint64_t need = h->vox_offset + h->data_bytes;
  auto voxels = read_voxels(src, l, [&](std::uint64_t got) {
    return "file holds " + bytes_text(h->vox_offset + got) + (gz ? " uncompressed" : "") +
           " bytes but the header needs " + bytes_text(need) + " (truncated or wrong dims)";
  });
  if (!voxels) return Error{voxels.error()};
  if (gz)
    if (auto why = src.check_end(); !why.empty()) return Error{why};
  Volume vol;
  vol.geometry = *geometry;
  vol.voxels = std::move(voxels->voxels);
  vol.bricks = std::move(voxels->bricks);
  return vol;
}

Result<Volume> read_metaimage(const std::string& path) {
  std::string head;
  {
    std::ifstream in(path, std::ios::binary);
    head.resize(1 << 16);
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
  }
  auto h = parse_metaimage_header(head, path);
  if (!h) return Error{h.error()};
  const bool local = h->data_file == "LOCAL";
  const std::string data_path = local ? path : h->data_file;
  if (!local)
    if (auto why = check_input_file(data_path, "MetaImage data"); !why.empty())
      return Error{"data file named by ElementDataFile: " + why};
  std::error_code ec;
  const std::uint64_t size = fs::file_size(data_path, ec);
  std::uint64_t offset = local ? h->data_offset : std::uint64_t(std::max<std::int64_t>(h->header_size, 0));
  if (!local && h->header_size == -1 && !h->compressed) offset = size >= h->data_bytes ? size - h->data_bytes : 0;
  if (offset > size) return Error{"data file " + data_path + " ends before its voxels"};
  RawLayout l;
  static const std::map<MetaElement, Elem> kTypes = {
      {MetaElement::u8, Elem::u8},   {MetaElement::i8, Elem::i8},   {MetaElement::u16, Elem::u16}, {MetaElement::i16, Elem::i16},
      {MetaElement::u32, Elem::u32}, {MetaElement::i32, Elem::i32}, {MetaElement::u64, Elem::u64}, {MetaElement::i64, Elem::i64},
      {MetaElement::f32, Elem::f32}, {MetaElement::f64, Elem::f64}};
  l.elem = kTypes.at(h->element);
  l.swap = h->big_endian != (std::endian::native == std::endian::big);
  l.count = h->voxels;
  const std::string where = local ? std::string("file") : "data file " + data_path;
  std::unique_ptr<ByteSource> src;
  if (h->compressed) {
    const std::uint64_t avail = size - offset;
    const std::uint64_t csize = h->compressed_size > 0 ? std::uint64_t(h->compressed_size) : avail;
    if (csize > avail)
      return Error{where + " holds " + bytes_text(avail) + " compressed bytes but CompressedDataSize says " + bytes_text(csize) +
                   " (truncated?)"};
    if (h->data_bytes > csize * kMaxDeflateRatio + 1024)
      return Error{where + " holds " + bytes_text(csize) + " compressed bytes, which cannot hold the " +
                   bytes_text(h->data_bytes) + " bytes of voxels the header needs (truncated or wrong DimSize)"};
    if (auto why = check_memory(std::max(csize + l.count * output_bytes(l), peak_bytes(l)), "the voxels"); !why.empty()) return Error{why};
    std::string compressed(csize, '\0');
    std::ifstream in(data_path, std::ios::binary);
    in.seekg(std::streamoff(offset));
    in.read(compressed.data(), std::streamsize(csize));
    src = std::make_unique<InflateSource>(std::move(compressed));
  } else {
    if (size - offset < h->data_bytes)
      return Error{where + " holds " + bytes_text(size - offset) + " bytes of voxels but the header needs " +
                   bytes_text(h->data_bytes) + " (truncated or wrong DimSize)"};
    if (auto why = check_memory(peak_bytes(l), "the voxels"); !why.empty()) return Error{why};
    auto gz = std::make_unique<GzSource>(data_path);
    if (!gz->ok() || !gz->skip(offset)) return Error{"cannot read " + data_path};
    src = std::move(gz);
  }
  auto geometry = itk_geometry(path);
  if (!geometry) return Error{geometry.error()};
  l.dims = geometry->dims;
  auto voxels = read_voxels(*src, l, [&](std::uint64_t got) {
    return where + " holds " + bytes_text(got) + " bytes of voxels after decompression but the header needs " +
           bytes_text(h->data_bytes) + " (truncated or wrong DimSize)";
  });
  if (!voxels) return Error{voxels.error()};
  Volume vol;
  vol.geometry = *geometry;
  vol.voxels = std::move(voxels->voxels);
  vol.bricks = std::move(voxels->bricks);
  return vol;
}

}  // namespace

Result<Volume> read_volume_file(const std::string& path) {
  if (auto why = check_input_file(path, "volume"); !why.empty()) return Error{why};
  const std::string ext = file_extension(path);
  if (!is_itk_volume_extension(ext))
    return Error{path + ": unsupported volume format '." + ext + "' (expected " + kItkVolumeExtensions + ")"};
  Result<Volume> vol = Error{""};
  try {
    vol = ext == "mha" || ext == "mhd" ? read_metaimage(path) : read_nifti(path, ext == "nii.gz");
  } catch (const std::bad_alloc&) {
    return Error{path + ": not enough memory for the voxels"};
  }
  if (!vol) return Error{path + ": " + vol.error()};
  if (auto why = vol->geometry.validate(); !why.empty()) return Error{path + ": " + why};
  // Scaled integers (read as float) and float files of whole numbers keep 16 or 8 bits.
  store_in_smallest_exact_type(*vol);
  return vol;
}

Result<Volume> read_volume(const std::string& path, const std::string& series_id, const LoadControl* control,
                           const DicomOptions& dicom) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path + ": file not found"};
  if (!fs::is_directory(path, ec))
    if (auto why = check_input_file(path, "volume"); !why.empty()) return Error{why};
  const std::string ext = file_extension(path);
  const bool itk_format = is_itk_volume_extension(ext);
  if (!fs::is_directory(path, ec) && itk_format) {
    if (!series_id.empty()) return field_error("series_uid", path + ": a series applies to DICOM input only");
    return read_volume_file(path);
  }
  if (fs::is_directory(path, ec) || ext == "dcm" || ext == "ima" || is_dicom_file(path))
    return read_dicom_volume(path, series_id, control, dicom);
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0) return Error{path + ": file is empty"};
  return Error{path + ": unsupported volume format" + (ext.empty() ? std::string() : " '." + ext + "'") +
               " (expected a DICOM folder or file, .nii, .nii.gz, .mha or .mhd)"};
}

Status write_volume_file(const std::string& path, const Volume& volume) {
  const std::string ext = file_extension(path);
  if (!is_itk_volume_extension(ext))
    return Error{path + ": unsupported output format '." + ext + "' (expected " + kItkVolumeExtensions + ")"};
  return std::visit(
      [&](const auto& voxels) -> Status {
        using T = typename std::decay_t<decltype(voxels)>::value_type;
        using ImageType = itk::Image<T, 3>;
        auto image = ImageType::New();
        typename ImageType::SizeType size;
        typename ImageType::SpacingType spacing;
        typename ImageType::PointType origin;
        typename ImageType::DirectionType dir;
        for (int a = 0; a < 3; ++a) {
          size[a] = itk::SizeValueType(volume.geometry.dims[a]);
          spacing[a] = volume.geometry.spacing_mm[a];
          origin[a] = volume.geometry.origin_mm[a];
          for (int b = 0; b < 3; ++b) dir[a][b] = volume.geometry.direction[b][a];
        }
        image->SetRegions(typename ImageType::RegionType(size));
        image->SetSpacing(spacing);
        image->SetOrigin(origin);
        image->SetDirection(dir);
        // Borrow the voxels: no second copy of the volume.
        image->GetPixelContainer()->SetImportPointer(const_cast<T*>(voxels.data()), voxels.size(), false);
        // Keep the real extension on the temporary file: ITK picks the writer by extension.
        return write_atomically(path, [&](const std::string& temp) -> Status {
          const std::string tmp_with_ext = temp + "." + ext;
          try {
            CaptureChatter chatter;
            auto writer = itk::ImageFileWriter<ImageType>::New();
            writer->SetFileName(tmp_with_ext);
            writer->SetInput(image);
            writer->Update();
          } catch (const itk::ExceptionObject& e) {
            std::error_code rm;
            std::filesystem::remove(tmp_with_ext, rm);
            std::filesystem::remove(fs::path(tmp_with_ext).replace_extension(".raw"), rm);
            return Error{path + ": cannot write volume (" + std::string(e.GetDescription()) + ")"};
          }
          std::error_code ec;
          if (ext == "mhd") {
            // ITK names the data file after the temporary header; the header must name the
            // final one. The data move into place first, the header (renamed by the caller) last.
            const fs::path raw_tmp = fs::path(tmp_with_ext).replace_extension(".raw");
            const fs::path raw_final = fs::path(path).replace_extension(".raw");
            std::ifstream in(tmp_with_ext, std::ios::binary);
            std::ostringstream text;
            text << in.rdbuf();
            in.close();
            std::string header = text.str();
            const std::string key = "ElementDataFile = ";
            const auto at = header.rfind(key);
            if (at == std::string::npos || !fs::exists(raw_tmp, ec)) {
              fs::remove(tmp_with_ext, ec);
              fs::remove(raw_tmp, ec);
              return Error{path + ": cannot write volume (ITK wrote no data file)"};
            }
            header = header.substr(0, at + key.size()) + raw_final.filename().string() + "\n";
            if (auto st = write_text_atomically(tmp_with_ext, header); !st) {
              fs::remove(raw_tmp, ec);
              return st;
            }
            fs::rename(raw_tmp, raw_final, ec);
            if (ec) {
              fs::remove(raw_tmp, ec);
              fs::remove(tmp_with_ext, ec);
              return Error{raw_final.string() + ": cannot write volume data (" + ec.message() + ")"};
            }
          }
          std::filesystem::rename(tmp_with_ext, temp, ec);
          if (ec) return Error{path + ": cannot write volume (" + ec.message() + ")"};
          return Ok{};
        });
      },
      volume.voxels);
}

}  // namespace rvx
