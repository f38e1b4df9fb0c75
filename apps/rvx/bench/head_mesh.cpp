#include "bench/head_mesh.h"

#include <zlib.h>

#include <itkShrinkImageFilter.h>
#include <itkBinaryBallStructuringElement.h>
#include <itkBinaryFillholeImageFilter.h>
#include <itkBinaryMorphologicalClosingImageFilter.h>
#include <itkBinaryMorphologicalOpeningImageFilter.h>
#include <itkBinaryThresholdImageFilter.h>
#include <itkConnectedComponentImageFilter.h>
#include <itkConstantPadImageFilter.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkRelabelComponentImageFilter.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <unordered_map>

#include "io/atomic_file.h"
#include "io/mask_surface.h"
#include "io/volume_io.h"

namespace rvx {
namespace {

using FloatImage = itk::Image<float, 3>;
using MaskImage = itk::Image<unsigned char, 3>;
using LabelImage = itk::Image<unsigned int, 3>;

// Cache format: magic, counts, float xyz per vertex, uint32 triple per face, then the CRC-32 of
// everything before it (a truncated or corrupted file is rebuilt, never read as geometry).
constexpr char kMagic[8] = {'R', 'V', 'X', 'M', 'E', 'S', 'H', '2'};
constexpr int kExtractVersion = 6;
constexpr unsigned kShrink = 2;  // bump when extraction or decimation changes

}  // namespace

Status write_mesh_cache(const std::string& path, const TriangleMesh& m) {
  std::string bytes;
  const std::uint64_t nv = m.vertices.size(), nf = m.triangles.size();
  bytes.append(kMagic, 8);
  bytes.append(reinterpret_cast<const char*>(&nv), 8);
  bytes.append(reinterpret_cast<const char*>(&nf), 8);
  bytes.append(reinterpret_cast<const char*>(m.vertices.data()), nv * sizeof(glm::vec3));
  bytes.append(reinterpret_cast<const char*>(m.triangles.data()), nf * sizeof(glm::uvec3));
  const std::uint32_t crc = std::uint32_t(crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), uInt(bytes.size())));
  bytes.append(reinterpret_cast<const char*>(&crc), 4);
  return write_text_atomically(path, bytes);
}

bool read_mesh_cache(const std::string& path, TriangleMesh& m) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const auto size = std::uint64_t(in.tellg());
  if (size < 28 || size > (1ull << 34)) return false;
  std::string bytes(size, '\0');
  in.seekg(0);
  in.read(bytes.data(), std::streamsize(size));
  if (!in) return false;
  std::uint64_t nv = 0, nf = 0;
  std::uint32_t crc = 0;
  std::memcpy(&nv, bytes.data() + 8, 8);
  std::memcpy(&nf, bytes.data() + 16, 8);
  if (std::memcmp(bytes.data(), kMagic, 8) != 0 || nv > (1ull << 28) || nf > (1ull << 28) ||
      size != 24 + nv * sizeof(glm::vec3) + nf * sizeof(glm::uvec3) + 4)
    return false;
  std::memcpy(&crc, bytes.data() + size - 4, 4);
  if (crc != std::uint32_t(crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), uInt(size - 4)))) return false;
  m.vertices.resize(nv);
  m.triangles.resize(nf);
  std::memcpy(m.vertices.data(), bytes.data() + 24, nv * sizeof(glm::vec3));
  std::memcpy(m.triangles.data(), bytes.data() + 24 + nv * sizeof(glm::vec3), nf * sizeof(glm::uvec3));
  return m.validate().empty();
}


std::string head_mesh_cache_dir() {
  if (const char* d = std::getenv("RVX_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::string(d) + "/rendervox";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/rendervox";
  return (std::filesystem::temp_directory_path() / "rendervox-cache").string();
}

Result<TriangleMesh> extract_head_surface(const std::string& mri_path, const HeadMeshParams& params) {
  // Read through our reader first: it names the file and the problem on bad input.
  auto volume = read_volume_file(mri_path);
  if (!volume) return Error{volume.error()};
  const VolumeGeometry geom = volume->geometry;
  try {
    // The mask in index space (origin 0, unit spacing, identity direction); the vertices are
    // taken to LPS mm with the volume's own geometry afterwards.
    auto image = FloatImage::New();
    FloatImage::SizeType size;
    for (int a = 0; a < 3; ++a) size[a] = itk::SizeValueType(geom.dims[a]);
    image->SetRegions(FloatImage::RegionType(size));
    image->Allocate();
    float* dst = image->GetBufferPointer();
    std::vector<float> values(geom.voxel_count());
    std::visit([&](const auto& v) { std::transform(v.begin(), v.end(), values.begin(), [](auto x) { return float(x); }); },
               volume->voxels);
    std::copy(values.begin(), values.end(), dst);
    double threshold = params.threshold;
    if (threshold <= 0.0) {
      std::vector<float> sorted = values;
      const std::size_t k = std::size_t(0.99 * double(sorted.size() - 1));
      std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(k), sorted.end());
      threshold = 0.25 * sorted[k];
    }
    auto th = itk::BinaryThresholdImageFilter<FloatImage, MaskImage>::New();
    th->SetInput(image);
    th->SetLowerThreshold(float(threshold));
    th->SetInsideValue(1);
    th->SetOutsideValue(0);
    // Meshing the 1 mm mask gives ~1.8M faces that OpenMesh decimates slowly; a 2 mm mask keeps
    // the outer shape with a quarter of that, still above every decimated count but 1M.
    auto shrink = itk::ShrinkImageFilter<MaskImage, MaskImage>::New();
    shrink->SetInput(th->GetOutput());
    shrink->SetShrinkFactors(kShrink);
    // Room around the head for the closing, and a closed surface where it touches the border.
    auto pad = itk::ConstantPadImageFilter<MaskImage, MaskImage>::New();
    pad->SetInput(shrink->GetOutput());
    MaskImage::SizeType margin;
    margin.Fill(3);
    pad->SetPadLowerBound(margin);
    pad->SetPadUpperBound(margin);
    pad->SetConstant(0);
    // Closing then opening: no thin tunnels or bridges, so the surface has few handles and
    // decimates down to a few hundred faces.
    using Ball = itk::BinaryBallStructuringElement<unsigned char, 3>;
    Ball ball2, ball1;
    ball2.SetRadius(2);
    ball2.CreateStructuringElement();
    ball1.SetRadius(1);
    ball1.CreateStructuringElement();
    auto closing = itk::BinaryMorphologicalClosingImageFilter<MaskImage, MaskImage, Ball>::New();
    closing->SetInput(pad->GetOutput());
    closing->SetKernel(ball2);
    closing->SetForegroundValue(1);
    auto opening = itk::BinaryMorphologicalOpeningImageFilter<MaskImage, MaskImage, Ball>::New();
    opening->SetInput(closing->GetOutput());
    opening->SetKernel(ball1);
    opening->SetForegroundValue(1);
    opening->SetBackgroundValue(0);
    // The largest face-connected component: islands and voxels touching only by corners go.
    auto cc = itk::ConnectedComponentImageFilter<MaskImage, LabelImage>::New();
    cc->SetInput(opening->GetOutput());
    cc->FullyConnectedOff();
    auto relabel = itk::RelabelComponentImageFilter<LabelImage, LabelImage>::New();
    relabel->SetInput(cc->GetOutput());  // label 1: the largest component
    auto largest = itk::BinaryThresholdImageFilter<LabelImage, MaskImage>::New();
    largest->SetInput(relabel->GetOutput());
    largest->SetLowerThreshold(1);
    largest->SetUpperThreshold(1);
    largest->SetInsideValue(1);
    largest->SetOutsideValue(0);
    auto fill = itk::BinaryFillholeImageFilter<MaskImage>::New();
    fill->SetInput(largest->GetOutput());
    fill->SetForegroundValue(1);
    fill->FullyConnectedOn();
    fill->Update();
    // The mask's voxels, placed in LPS: the chain kept the original index space as physical
    // space (origin 0, unit spacing), so a mask voxel's physical point is an original index.
    MaskImage::Pointer mask = fill->GetOutput();
    const auto region = mask->GetLargestPossibleRegion();
    MaskImage::PointType first;
    mask->TransformIndexToPhysicalPoint(region.GetIndex(), first);
    const auto spacing = mask->GetSpacing();
    VolumeGeometry mask_grid;
    for (int a = 0; a < 3; ++a) mask_grid.dims[a] = int(region.GetSize()[a]);
    mask_grid.origin_mm = geom.index_to_world({first[0], first[1], first[2]});
    mask_grid.spacing_mm = geom.spacing_mm * glm::dvec3(spacing[0], spacing[1], spacing[2]);
    mask_grid.direction = geom.direction;
    const unsigned char* buffer = mask->GetBufferPointer();
    const std::vector<std::uint8_t> inside(buffer, buffer + mask_grid.voxel_count());
    auto surface = mask_surface(mask_grid, inside, "head");
    if (!surface) return Error{mri_path + ": no surface above threshold " + std::to_string(threshold)};
    return surface;
  } catch (const itk::ExceptionObject& e) {
    return Error{mri_path + ": surface extraction failed (" + std::string(e.GetDescription()) + ")"};
  }
}

TriangleMesh split_at_edge_midpoints(const TriangleMesh& m) {
  TriangleMesh out;
  out.name = m.name;
  out.vertices = m.vertices;
  out.triangles.reserve(4 * m.triangles.size());
  std::unordered_map<std::uint64_t, unsigned> midpoint;  // shared by the edge's two faces
  midpoint.reserve(2 * m.triangles.size());
  auto mid = [&](unsigned a, unsigned b) {
    const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
    auto [it, inserted] = midpoint.try_emplace(key, unsigned(out.vertices.size()));
    if (inserted) out.vertices.push_back(0.5f * (m.vertices[a] + m.vertices[b]));
    return it->second;
  };
  for (const auto& t : m.triangles) {
    const unsigned ab = mid(t.x, t.y), bc = mid(t.y, t.z), ca = mid(t.z, t.x);
    out.triangles.push_back({t.x, ab, ca});
    out.triangles.push_back({ab, t.y, bc});
    out.triangles.push_back({ca, bc, t.z});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

Result<TriangleMesh> resample_mesh_faces(const TriangleMesh& mesh, std::size_t target_faces) {
  // Above the mesh's own count: decimate to target / 4^k, then k 1-to-4 splits at the edge
  // midpoints (exactly four faces of one; the surface itself is unchanged, as a finer scan's
  // mesh of the same head would be, where smoothing subdivision would add folds and area).
  int subdivisions = 0;
  std::size_t decimate_to = target_faces;
  while (decimate_to > mesh.triangles.size()) {
    decimate_to = (decimate_to + 3) / 4;
    ++subdivisions;
  }
  auto decimated = decimate_mesh(mesh, decimate_to);
  if (!decimated) return Error{decimated.error()};
  TriangleMesh out = std::move(decimated.value());
  for (int k = 0; k < subdivisions; ++k) out = split_at_edge_midpoints(out);
  out.rgba = mesh.rgba;
  out.transform = mesh.transform;
  return out;
}

Result<std::vector<TriangleMesh>> cached_head_meshes(const std::string& mri_path,
                                                     const HeadMeshParams& params,
                                                     const std::vector<std::size_t>& face_counts,
                                                     std::string* log) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(mri_path, ec)) return Error{mri_path + ": file not found"};
  const auto bytes = fs::file_size(mri_path, ec);
  const auto mtime = fs::last_write_time(mri_path, ec).time_since_epoch().count();
  std::ostringstream key;
  key << fs::absolute(mri_path).string() << '|' << bytes << '|' << mtime << '|' << params.threshold
      << '|' << kExtractVersion;
  const std::size_t hash = std::hash<std::string>{}(key.str());
  const std::string dir = head_mesh_cache_dir();
  fs::create_directories(dir, ec);
  auto cache_path = [&](std::size_t faces) {
    std::ostringstream p;
    p << dir << "/head-" << std::hex << hash << std::dec << "-" << faces << ".rvxmesh";
    return p.str();
  };

  std::vector<TriangleMesh> out(face_counts.size());
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < face_counts.size(); ++i) {
    if (read_mesh_cache(cache_path(face_counts[i]), out[i])) {
      out[i].name = "head " + std::to_string(out[i].triangles.size()) + " faces";
    } else {
      missing.push_back(i);
    }
  }
  if (missing.empty()) return out;

  // Full surface: cached too (the expensive step).
  TriangleMesh full;
  if (!read_mesh_cache(cache_path(0), full)) {
    if (log) *log += "extracting the head surface of " + mri_path + "\n";
    auto extracted = extract_head_surface(mri_path, params);
    if (!extracted) return Error{extracted.error()};
    full = std::move(extracted.value());
    if (auto st = write_mesh_cache(cache_path(0), full); !st) return Error{st.error()};
  }
  // Coarser meshes are decimated from the next finer one: the chain costs one decimation.
  std::sort(missing.begin(), missing.end(),
            [&](std::size_t a, std::size_t b) { return face_counts[a] > face_counts[b]; });
  const TriangleMesh* source = &full;
  TriangleMesh previous;
  for (std::size_t i : missing) {
    if (log) *log += "decimating to " + std::to_string(face_counts[i]) + " faces\n";
    const TriangleMesh& from = (source->triangles.size() >= face_counts[i]) ? *source : full;
    auto resampled = resample_mesh_faces(from, face_counts[i]);
    if (!resampled) return Error{resampled.error()};
    out[i] = std::move(resampled.value());
    out[i].name = "head " + std::to_string(out[i].triangles.size()) + " faces";
    if (auto st = write_mesh_cache(cache_path(face_counts[i]), out[i]); !st) return Error{st.error()};
    if (face_counts[i] <= full.triangles.size()) {
      previous = out[i];
      source = &previous;
    }
  }
  return out;
}

}  // namespace rvx
