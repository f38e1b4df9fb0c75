#pragma once
// What a file is, by its name: the extension, and which volume formats ITK reads here.
#include <string>

namespace rvx {

// "file.ext" -> "ext" in lower case, with ".nii.gz" style double extensions kept whole ("nii.gz").
std::string file_extension(const std::string& path);

// NIfTI (.nii, .nii.gz) and MetaImage (.mha, .mhd): the volume files read and written through ITK.
bool is_itk_volume_extension(const std::string& extension);
inline constexpr const char* kItkVolumeExtensions = ".nii, .nii.gz, .mha or .mhd";

// OFF, OBJ, STL and PLY: the mesh files read and written through OpenMesh.
bool is_mesh_extension(const std::string& extension);

// Scene files (io/scene_file.h).
inline constexpr const char* kSceneFileExtension = "rvxscene";

}  // namespace rvx
