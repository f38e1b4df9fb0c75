// The one output-path check of every command that writes a file, and the extension lists its
// messages name.
#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "io/file_types.h"
#include "test_support.h"

namespace rvx {
namespace {

TEST(CheckOutputPath, AcceptsTheExtensionInAnyCaseInAnExistingFolder) {
  const test::ScratchDir dir("rvx_output_path");
  EXPECT_EQ(check_output_path(dir / "frame.png", "png"), "");
  EXPECT_EQ(check_output_path(dir / "FRAME.PNG", "png"), "");
  EXPECT_EQ(check_output_path("frame.png", "png"), "");  // the working folder
}

TEST(CheckOutputPath, NamesTheExtensionAndThePath) {
  EXPECT_EQ(check_output_path("frame.jpg", "png"), "must end in .png, not 'frame.jpg'");
  EXPECT_EQ(check_output_path("frame", "png"), "must end in .png, not 'frame'");
  EXPECT_EQ(check_output_path("stats.json.txt", "json"), "must end in .json, not 'stats.json.txt'");
}

TEST(CheckOutputPath, NamesAMissingFolder) {
  const test::ScratchDir dir("rvx_output_path");
  const std::string missing = (dir.path() / "no_such_folder").string();
  EXPECT_EQ(check_output_path(missing + "/frame.png", "png"), "folder '" + missing + "' does not exist");
  // A file where the folder should be.
  const std::string file = dir.write("plain_file", "x");
  EXPECT_EQ(check_output_path(file + "/frame.png", "png"), "folder '" + file + "' does not exist");
}

TEST(CheckOutputPath, AnyOfSeveralExtensions) {
  const test::ScratchDir dir("rvx_output_path");
  for (const char* name : {"ct.nii", "ct.nii.gz", "CT.NII.GZ", "ct.mha", "ct.mhd"})
    EXPECT_EQ(check_output_path(dir / name, kItkVolumeExtensionList), "") << name;
  EXPECT_EQ(check_output_path("ct.gz", kItkVolumeExtensionList),
            "must end in .nii, .nii.gz, .mha or .mhd, not 'ct.gz'");
}

TEST(FileTypes, ItkVolumeExtensions) {
  EXPECT_EQ(extension_list(kItkVolumeExtensionList), kItkVolumeExtensions);
  for (const char* ext : kItkVolumeExtensionList) EXPECT_TRUE(is_itk_volume_extension(ext)) << ext;
  for (const char* ext : {"gz", "nii.bz2", "png", "dcm", ""}) EXPECT_FALSE(is_itk_volume_extension(ext)) << ext;
  const char* one[] = {"png"};
  EXPECT_EQ(extension_list(one), ".png");
  const char* two[] = {"svg", "csv"};
  EXPECT_EQ(extension_list(two), ".svg or .csv");
}

}  // namespace
}  // namespace rvx
