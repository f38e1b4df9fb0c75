#include "io/volume_io.h"

#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkImportImageFilter.h>

#include <filesystem>

#include "io/atomic_file.h"
#include "io/nifti_header.h"

namespace rvx {
namespace {

// Refuse headers that claim more voxels than any scanner produces before ITK allocates them.
constexpr std::uint64_t kMaxVoxels = 2048ull * 2048ull * 2048ull;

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

}  // namespace

Result<Volume> read_volume_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path + ": file not found"};
  if (fs::is_directory(path, ec)) return Error{path + ": is a folder, not a volume file"};
  const std::string ext = file_extension(path);
  if (ext != "nii" && ext != "nii.gz" && ext != "mha" && ext != "mhd")
    return Error{path + ": unsupported volume format '." + ext + "' (expected .nii, .nii.gz, .mha, .mhd)"};
  if (fs::file_size(path, ec) == 0) return Error{path + ": file is empty"};
  if (ext == "nii" || ext == "nii.gz")
    if (auto why = check_nifti_header(path); !why.empty()) return Error{path + ": " + why};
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
    if (io->GetNumberOfComponents() != 1)
      return Error{path + ": expected scalar voxels, file has " +
                   std::to_string(io->GetNumberOfComponents()) + " components per voxel"};
    using C = itk::IOComponentEnum;
    Result<Volume> vol = Error{""};
    switch (io->GetComponentType()) {
      case C::UCHAR: vol = read_as<std::uint8_t>(path, io); break;
      case C::CHAR:
      case C::SHORT: vol = read_as<std::int16_t>(path, io); break;
      case C::USHORT: vol = read_as<std::uint16_t>(path, io); break;
      default: vol = read_as<float>(path, io); break;
    }
    if (vol.ok())
      if (auto why = vol->geometry.validate(); !why.empty()) return Error{path + ": " + why};
    return vol;
  } catch (const itk::ExceptionObject& e) {
    return Error{path + ": cannot read volume (" + std::string(e.GetDescription()) + ")"};
  } catch (const std::exception& e) {
    return Error{path + ": cannot read volume (" + std::string(e.what()) + ")"};
  }
}

Status write_volume_file(const std::string& path, const Volume& volume) {
  const std::string ext = file_extension(path);
  if (ext != "nii" && ext != "nii.gz" && ext != "mha" && ext != "mhd")
    return Error{path + ": unsupported output format '." + ext + "'"};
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
