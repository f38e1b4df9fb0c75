#include "io/volume_io.h"

#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkImportImageFilter.h>

#include <zlib.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/atomic_file.h"
#include "io/file_types.h"
#include "io/dicom_series.h"

namespace rvx {
namespace {

// Refuse headers that claim more voxels than any scanner produces before ITK allocates them.
constexpr std::uint64_t kMaxVoxels = 2048ull * 2048ull * 2048ull;

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : 0;
}

std::string gib(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GiB", double(bytes) / double(1ull << 30));
  return buf;
}

struct NiftiCheck {
  std::string problem;
  bool rescaled = false;  // scl_slope/scl_inter present: voxels become float
};

// Checks a NIfTI-1 header before ITK sees it: ITK allocates whatever the header claims, so
// inconsistent or absurd dims, and files too short for their voxels, are refused here.
NiftiCheck check_nifti_header(const std::string& path, bool gz) {
  NiftiCheck out;
  unsigned char h[348];
  {
    gzFile f = gzopen(path.c_str(), "rb");
    if (!f) return {"cannot open file"};
    const int n = gzread(f, h, sizeof h);
    gzclose(f);
    if (n < int(sizeof h)) return {"file is too short for a NIfTI header (" + std::to_string(std::max(n, 0)) + " bytes)"};
  }
  std::int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, h, 4);
  bool swap = false;
  if (sizeof_hdr != 348) {
    const std::uint32_t u = std::uint32_t(sizeof_hdr);
    const std::uint32_t s = (u >> 24) | ((u >> 8) & 0xff00u) | ((u << 8) & 0xff0000u) | (u << 24);
    if (s == 348) swap = true;
    else if (sizeof_hdr == 540 || s == 540) return out;  // NIfTI-2: ITK checks, sizes checked after
    else return {"not a NIfTI-1 header (sizeof_hdr " + std::to_string(sizeof_hdr) + ")"};
  }
  auto i16 = [&](int off) {
    std::uint16_t v;
    std::memcpy(&v, h + off, 2);
    if (swap) v = std::uint16_t((v >> 8) | (v << 8));
    return std::int16_t(v);
  };
  auto f32 = [&](int off) {
    std::uint32_t v;
    std::memcpy(&v, h + off, 4);
    if (swap) v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
    float f;
    std::memcpy(&f, &v, 4);
    return f;
  };
  const int ndim = i16(40);
  if (ndim < 1 || ndim > 7) return {"inconsistent header: dim[0] = " + std::to_string(ndim) + " (must be 1..7)"};
  std::uint64_t voxels = 1;
  for (int d = 1; d <= ndim; ++d) {
    const int n = i16(40 + 2 * d);
    if (n < 1)
      return {"inconsistent header: dim[" + std::to_string(d) + "] = " + std::to_string(n) + " with dim[0] = " +
              std::to_string(ndim)};
    voxels *= std::uint64_t(n);
  }
  const int bitpix = i16(72);
  const int datatype = i16(70);
  int expected_bits = 0;
  switch (datatype) {
    case 2: case 256: expected_bits = 8; break;            // uint8, int8
    case 4: case 512: expected_bits = 16; break;           // int16, uint16
    case 8: case 16: case 768: expected_bits = 32; break;  // int32, float32, uint32
    case 64: case 1024: case 1280: expected_bits = 64; break;
    case 128: expected_bits = 24; break;                  // rgb24
    case 32: expected_bits = 64; break;                   // complex64
    default: return {"unsupported or invalid NIfTI datatype " + std::to_string(datatype)};
  }
  if (bitpix != expected_bits)
    return {"inconsistent header: bitpix " + std::to_string(bitpix) + " does not match datatype " +
            std::to_string(datatype)};
  const std::uint64_t bytes = voxels * std::uint64_t(bitpix / 8);
  if (voxels > kMaxVoxels) return {"header claims an absurd image size (" + std::to_string(voxels) + " voxels)"};
  if (const auto ram = physical_memory_bytes(); ram && bytes > ram)
    return {"header claims " + gib(bytes) + " of voxels, more than this machine's " + gib(ram) + " of memory"};
  const float vox_offset = f32(108);
  const bool single_file = std::memcmp(h + 344, "n+1", 4) == 0;
  if (single_file) {
    if (!(vox_offset >= 348.f)) return {"inconsistent header: vox_offset " + std::to_string(vox_offset)};
    const std::uint64_t need = std::uint64_t(vox_offset) + bytes;
    std::error_code ec;
    if (!gz) {
      const auto size = std::filesystem::file_size(path, ec);
      if (!ec && size < need)
        return {"file holds " + std::to_string(size) + " bytes but the header needs " + std::to_string(need) +
                " (truncated or wrong dims)"};
    } else {
      // gzip keeps the uncompressed size (mod 2^32) in its last 4 bytes. When it matches, trust
      // it; otherwise (a cut-off file has garbage there, or the data exceed 4 GiB) count the
      // decompressed bytes, so a short file is refused instead of read as zeros.
      std::uint64_t isize = 0;
      bool have_isize = false;
      {
        std::ifstream in(path, std::ios::binary | std::ios::ate);
        const auto end = std::uint64_t(in.tellg());
        if (in && end >= 18) {
          in.seekg(std::streamoff(end - 4));
          unsigned char t[4];
          in.read(reinterpret_cast<char*>(t), 4);
          isize = std::uint64_t(t[0]) | std::uint64_t(t[1]) << 8 | std::uint64_t(t[2]) << 16 | std::uint64_t(t[3]) << 24;
          have_isize = bool(in);
        }
      }
      const bool small = need < (1ull << 32);
      if (have_isize && small && isize < need)
        return {"file holds " + std::to_string(isize) + " uncompressed bytes but the header needs " +
                std::to_string(need) + " (truncated or wrong dims)"};
      if (!(have_isize && small && isize == need)) {
        gzFile f = gzopen(path.c_str(), "rb");
        if (!f) return {"cannot open file"};
        std::vector<char> scratch(1 << 20);
        std::uint64_t total = 0;
        int n = 0;
        while (total < need && (n = gzread(f, scratch.data(), unsigned(scratch.size()))) > 0) total += std::uint64_t(n);
        gzclose(f);
        if (total < need)
          return {"file holds " + std::to_string(total) + " uncompressed bytes but the header needs " +
                  std::to_string(need) + " (truncated or wrong dims)"};
      }
    }
  }
  for (int d = 1; d <= std::min(ndim, 3); ++d) {
    const float p = f32(76 + 4 * d);
    if (!std::isfinite(p) || p == 0.f) return {"inconsistent header: pixdim[" + std::to_string(d) + "] = " + std::to_string(p)};
  }
  // Any scl_slope/scl_inter: read as float so ITK's rescale cannot overflow an integer type
  // (labels and plain CT/MR carry none and keep their type).
  const float slope = f32(112), inter = f32(116);
  out.rescaled = std::isfinite(slope) && slope != 0.f && (slope != 1.f || inter != 0.f);
  return out;
}

template <class T>
Result<Volume> read_as(const std::string& path, itk::ImageIOBase* io) {
  using ImageType = itk::Image<T, 3>;
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(path);
  reader->SetImageIO(io);
  reader->Update();
  typename ImageType::Pointer image = reader->GetOutput();
  const auto region = image->GetLargestPossibleRegion();
  Volume vol;
  auto& g = vol.geometry;
  for (int a = 0; a < 3; ++a) {
    g.dims[a] = int(region.GetSize()[a]);
    g.spacing_mm[a] = image->GetSpacing()[a];
    g.origin_mm[a] = image->GetOrigin()[a];
    for (int b = 0; b < 3; ++b) g.direction[b][a] = image->GetDirection()[a][b];  // column b = axis b
  }
  const T* src = image->GetBufferPointer();
  std::vector<T> voxels(src, src + g.voxel_count());
  vol.voxels = std::move(voxels);
  return vol;
}

// Reads the file's own voxel type straight into the Volume's buffer (no second copy, so the
// peak stays one volume).
template <class T>
Result<Volume> read_direct(itk::ImageIOBase* io) {
  const unsigned nd = io->GetNumberOfDimensions();
  itk::ImageIORegion region(nd);
  for (unsigned d = 0; d < nd; ++d) {
    region.SetIndex(d, 0);
    region.SetSize(d, io->GetDimensions(d));
  }
  io->SetIORegion(region);
  Volume vol;
  auto& g = vol.geometry;
  g.dims = {1, 1, 1};
  for (unsigned a = 0; a < std::min(nd, 3u); ++a) {
    g.dims[int(a)] = int(io->GetDimensions(a));
    g.spacing_mm[int(a)] = io->GetSpacing(a);
    g.origin_mm[int(a)] = io->GetOrigin(a);
    const std::vector<double> axis = io->GetDirection(a);  // column a, in LPS
    for (unsigned b = 0; b < std::min<std::size_t>(axis.size(), 3); ++b) g.direction[int(a)][int(b)] = axis[b];
  }
  if (nd == 2) g.direction[2] = glm::cross(g.direction[0], g.direction[1]);
  std::vector<T> voxels(g.voxel_count());
  io->Read(voxels.data());
  vol.voxels = std::move(voxels);
  return vol;
}

}  // namespace

Result<Volume> read_volume_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path + ": file not found"};
  if (fs::is_directory(path, ec)) return Error{path + ": is a folder, not a volume file"};
  const std::string ext = file_extension(path);
  if (!is_itk_volume_extension(ext))
    return Error{path + ": unsupported volume format '." + ext + "' (expected " + kItkVolumeExtensions + ")"};
  if (fs::file_size(path, ec) == 0) return Error{path + ": file is empty"};
  bool force_float = false;
  if (ext == "nii" || ext == "nii.gz") {
    const NiftiCheck check = check_nifti_header(path, ext == "nii.gz");
    if (!check.problem.empty()) return Error{path + ": " + check.problem};
    force_float = check.rescaled;
  }
  try {
    itk::ImageIOBase::Pointer io =
        itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::CommonEnums::IOFileMode::ReadMode);
    if (!io) return Error{path + ": not a readable NIfTI/MetaImage file"};
    io->SetFileName(path);
    io->ReadImageInformation();
    if (io->GetNumberOfDimensions() < 2 || io->GetNumberOfDimensions() > 4)
      return Error{path + ": expected a 3D image, file has " +
                   std::to_string(io->GetNumberOfDimensions()) + " dimensions"};
    std::uint64_t voxels = 1;
    for (unsigned d = 0; d < io->GetNumberOfDimensions(); ++d) {
      const auto n = io->GetDimensions(d);
      if (n == 0) return Error{path + ": image has zero size along axis " + std::to_string(d)};
      if (d >= 3 && n != 1) return Error{path + ": 4D images (time series) are not supported"};
      voxels *= n;
      if (voxels > kMaxVoxels) return Error{path + ": header claims an absurd image size"};
    }
    if (const auto ram = physical_memory_bytes(); ram && voxels * io->GetComponentSize() > ram)
      return Error{path + ": header claims " + gib(voxels * io->GetComponentSize()) +
                   " of voxels, more than this machine's " + gib(ram) + " of memory"};
    if (io->GetNumberOfComponents() != 1)
      return Error{path + ": expected scalar voxels, file has " +
                   std::to_string(io->GetNumberOfComponents()) + " components per voxel"};
    using C = itk::IOComponentEnum;
    Result<Volume> vol = Error{""};
    const auto type = io->GetComponentType();
    if (force_float) vol = read_as<float>(path, io);
    else if (type == C::UCHAR) vol = read_direct<std::uint8_t>(io);
    else if (type == C::SHORT) vol = read_direct<std::int16_t>(io);
    else if (type == C::USHORT) vol = read_direct<std::uint16_t>(io);
    else if (type == C::FLOAT) vol = read_direct<float>(io);
    else switch (type) {  // converted on the way in
      case C::UCHAR: vol = read_as<std::uint8_t>(path, io); break;
      case C::CHAR:
      case C::SHORT: vol = read_as<std::int16_t>(path, io); break;
      case C::USHORT: vol = read_as<std::uint16_t>(path, io); break;
      default: vol = read_as<float>(path, io); break;
    }
    if (vol.ok()) {
      if (auto why = vol->geometry.validate(); !why.empty()) return Error{path + ": " + why};
      // Scaled integers (read as float above) and float files of whole numbers keep 16 or 8 bits.
      store_in_smallest_exact_type(*vol);
    }
    return vol;
  } catch (const itk::ExceptionObject& e) {
    return Error{path + ": cannot read volume (" + std::string(e.GetDescription()) + ")"};
  } catch (const std::exception& e) {
    return Error{path + ": cannot read volume (" + std::string(e.what()) + ")"};
  }
}

Result<Volume> read_volume(const std::string& path, const std::string& series_id, const LoadControl* control) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path + ": file not found"};
  const std::string ext = file_extension(path);
  const bool itk_format = is_itk_volume_extension(ext);
  if (!fs::is_directory(path, ec) && itk_format) {
    if (!series_id.empty()) return field_error("series_uid", path + ": a series applies to DICOM input only");
    return read_volume_file(path);
  }
  if (fs::is_directory(path, ec) || ext == "dcm" || ext == "ima" || is_dicom_file(path))
    return read_dicom_volume(path, series_id, control);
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
            auto writer = itk::ImageFileWriter<ImageType>::New();
            writer->SetFileName(tmp_with_ext);
            writer->SetInput(image);
            writer->Update();
          } catch (const itk::ExceptionObject& e) {
            std::filesystem::remove(tmp_with_ext);
            return Error{path + ": cannot write volume (" + std::string(e.GetDescription()) + ")"};
          }
          std::error_code ec;
          std::filesystem::rename(tmp_with_ext, temp, ec);
          if (ec) return Error{path + ": cannot write volume (" + ec.message() + ")"};
          return Ok{};
        });
      },
      volume.voxels);
}

}  // namespace rvx
