#pragma once
// A scalar volume: voxels plus their placement in patient space (LPS, millimetres).
//
// index_to_world(ijk) = origin_mm + direction * (spacing_mm ⊙ ijk), as in DICOM and ITK:
// the columns of `direction` are the unit directions of the i, j and k axes in LPS.
// Voxel centres sit at integer indices; the volume covers [-0.5, dims-0.5] in index space.
#include <glm/glm.hpp>

#include <array>
#include <memory>
#include <optional>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "scene/patient_study.h"

namespace rvx {

struct VolumeGeometry {
  glm::ivec3 dims{0, 0, 0};
  glm::dvec3 spacing_mm{1.0, 1.0, 1.0};
  glm::dvec3 origin_mm{0.0, 0.0, 0.0};
  glm::dmat3 direction{1.0};  // columns: i, j, k axis directions in LPS

  std::size_t voxel_count() const {
    return std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z);
  }
  std::size_t linear_index(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(dims.y) + std::size_t(j)) * std::size_t(dims.x) +
           std::size_t(i);
  }
  // Matrix taking (i, j, k, 1) to LPS mm.
  glm::dmat4 index_to_world_matrix() const;
  glm::dmat4 world_to_index_matrix() const;
  glm::dvec3 index_to_world(const glm::dvec3& ijk) const;
  glm::dvec3 world_to_index(const glm::dvec3& lps_mm) const;
  // The eight corners of the voxel-covered box [-0.5, dims-0.5] in LPS mm.
  std::array<glm::dvec3, 8> world_corners() const;
  glm::dvec3 world_center() const;
  double min_spacing_mm() const;
  // Empty string if the geometry is usable; otherwise what is wrong with it.
  std::string validate() const;
};

// One copy of the voxels in the type the file had (a 512×512×600 CT stays 16-bit).
using VoxelStorage = std::variant<std::vector<std::uint8_t>, std::vector<std::int16_t>,
                                  std::vector<std::uint16_t>, std::vector<float>>;

struct VolumeBricks;  // scene/volume_bricks.h

struct Volume {
  VolumeGeometry geometry;
  VoxelStorage voxels = std::vector<float>{};
  std::string modality;  // "CT", "MR", ... when known
  std::optional<PatientStudy> patient_study;  // from DICOM sources
  // DICOM only: FrameOfReferenceUID (plans and structure sets must share it) and the
  // PatientPosition code (HFS, ...) the images were taken in; empty when unknown.
  std::string frame_of_reference_uid;
  std::string patient_position;
  // The voxels' brick ranges when a reader built them while reading (scene/volume_bricks.h);
  // null otherwise. They name the buffer and a fingerprint of the voxels they were built from,
  // so a copy or a conversion of the voxels ignores them; whoever edits voxels in place resets it.
  std::shared_ptr<const VolumeBricks> bricks;

  double value(int i, int j, int k) const;
  // Minimum and maximum finite voxel value; {0, 0} for an empty volume or one without any.
  // Integer voxels with their bricks (`bricks`) take it from the bricks' ranges.
  std::pair<double, double> value_range() const;
  // NaN and infinite voxels (float volumes only; readers keep them as the file has them).
  std::size_t non_finite_count() const;
  std::size_t voxel_bytes() const;
  const char* datatype_name() const;  // "uint8", "int16", "uint16", "float32"
};

// Float voxels that are all whole numbers within the range of uint8, int16 or uint16 are moved
// into the smallest of those: the same values (so the same images), a half or a quarter of the
// memory, and the renderer's integer sample paths. A file's scaling (NIfTI scl_slope/scl_inter,
// e.g. dcm2niix CTs in HU with intercept -1024) or a float file written from integer data gives
// such volumes. Returns true when it changed the type; other volumes are left as they are.
bool store_in_smallest_exact_type(Volume& volume);

}  // namespace rvx
