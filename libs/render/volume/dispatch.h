#pragma once
// The volume half's choice made once per frame: the voxel type (the volume keeps its file's type)
// becomes a template parameter of the per-sample code.
#include <cstdint>
#include <type_traits>
#include <variant>

#include "scene/volume.h"

namespace rvx {

// f(std::type_identity<Voxel>{}) with the volume's voxel type; uint8 when there is no volume
// (the per-ray code then never samples).
template <class F>
decltype(auto) with_voxel_type(const Volume* volume, F&& f) {
  if (!volume) return f(std::type_identity<std::uint8_t>{});
  return std::visit(
      [&](const auto& voxels) -> decltype(auto) {
        return f(std::type_identity<typename std::decay_t<decltype(voxels)>::value_type>{});
      },
      volume->voxels);
}

}  // namespace rvx
