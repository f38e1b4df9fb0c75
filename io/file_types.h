#pragma once
// What a file is, by its name: the extension, and which volume formats ITK reads here.
#include <array>
#include <span>
#include <string>

namespace rvx {

// "file.ext" -> "ext" in lower case, with ".nii.gz" style double extensions kept whole ("nii.gz").
std::string file_extension(const std::string& path);

// NIfTI (.nii, .nii.gz) and MetaImage (.mha, .mhd): the volume files read and written through ITK.
inline constexpr std::array<const char*, 4> kItkVolumeExtensionList = {"nii", "nii.gz", "mha", "mhd"};
bool is_itk_volume_extension(const std::string& extension);
// kItkVolumeExtensionList for messages (extension_list of it).
inline constexpr const char* kItkVolumeExtensions = ".nii, .nii.gz, .mha or .mhd";

// OFF, OBJ, STL and PLY: the mesh files read and written through OpenMesh.
bool is_mesh_extension(const std::string& extension);

// Scene files (io/scene_file.h).
inline constexpr const char* kSceneFileExtension = "rvxscene";
// For messages: {"nii", "mha", "mhd"} -> ".nii, .mha or .mhd".
std::string extension_list(std::span<const char* const> extensions);

}  // namespace rvx
