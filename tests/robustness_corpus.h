#pragma once
// The robustness corpus's inputs (issue 14), shared by the run through the rvx executable
// (apps/rvx_robustness_corpus_test.cpp) and the in-process run of the same readers and the
// caster under the sanitizers (io/reader_corpus_test.cpp): the seeds, and per seed the file as
// it is, cut at up to 8 lengths and with 1-3 bits flipped 6 times (fixed seeds).
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace rvx::corpus {

inline const std::filesystem::path kFuzzCorpus = std::filesystem::path(RVX_SOURCE_DIR) / "tests/fuzz/corpus";
inline const std::string kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Seed {
  std::string name;  // file name to write (its extension picks the reader)
  std::string bytes;
};

// Seeds from a fuzz corpus folder; `strip_selector`: drop the mesh harness' format byte.
inline std::vector<Seed> seeds(const std::string& harness, const std::vector<std::string>& names, bool strip_selector = false) {
  std::vector<Seed> out;
  for (const auto& n : names) {
    std::string b = slurp(kFuzzCorpus / harness / n);
    if (b.empty()) continue;
    if (strip_selector) b.erase(0, 1);
    out.push_back({n, b});
  }
  return out;
}

// (tag, bytes): the seed, its truncations and its bit flips.
inline std::vector<std::pair<std::string, std::string>> variants(const Seed& seed) {
  std::vector<std::pair<std::string, std::string>> out = {{"orig", seed.bytes}};
  const std::size_t n = seed.bytes.size();
  for (std::size_t cut : {std::size_t(1), std::size_t(7), std::size_t(100), std::size_t(350), n / 3, n / 2, n - n / 5, n - 1})
    if (cut > 0 && cut < n) out.push_back({"cut" + std::to_string(cut), seed.bytes.substr(0, cut)});
  std::mt19937 rng(std::uint32_t(1234 + std::hash<std::string>{}(seed.name) % 1000));
  for (int f = 0; f < 6 && n > 0; ++f) {
    std::string b = seed.bytes;
    const int flips = 1 + f % 3;
    for (int k = 0; k < flips; ++k) b[rng() % n] ^= char(1 << (rng() % 8));
    out.push_back({"flip" + std::to_string(f), b});
  }
  return out;
}

// The groups' seeds (the same in both runs).
inline std::vector<Seed> nifti_seeds() {
  return seeds("nifti", {"dt4.nii", "dt16.nii.gz", "dt2.nii", "dt64.nii", "nan.nii", "multimember.nii.gz", "2d.nii"});
}
inline std::vector<Seed> metaimage_seeds() {
  return seeds("metaimage", {"MET_SHORT.mha", "MET_FLOAT_z.mha", "MET_UCHAR.mha", "MET_DOUBLE_z.mha"});
}
inline std::vector<Seed> dicom_seeds() {
  std::vector<Seed> out;
  for (const std::string n : {"CT_small.dcm", "MR_small_RLE.dcm", "MR_small_jp2klossless.dcm", "rtdose.dcm", "MR_small_jpeg_ls_lossless.dcm"})
    out.push_back({n, slurp(kPydicom + "/" + n)});
  return out;
}
inline std::vector<Seed> mesh_seeds() {
  return seeds("mesh", {"cube_colours.off", "u.obj", "two.stl", "tri_le.ply", "mesh_with_colors.off", "colored_tetra.ply", "tetrahedron.off"},
               true);
}
// RT Plans (PyMedPhys' real plans, pydicom's, generated ones) and RT Structure Sets.
inline std::vector<Seed> rt_plan_seeds() {
  return seeds("rt_plan", {"pymedphys_24mm_x_20mm_rectangle.dcm", "pydicom_rtplan.dcm", "gen_mlc.dcm", "gen_arc_mlcy.dcm"});
}
inline std::vector<Seed> rt_struct_seeds() { return seeds("rt_struct", {"pydicom_rtstruct.dcm", "gen_rois.dcm"}); }
// Hand-made: a NaN in the sform, a corrupt magic (read as Analyze before, with a flip).
inline std::vector<Seed> handmade_nifti() {
  std::string b = slurp(kFuzzCorpus / "nifti" / "dt4.nii");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (b.size() >= 324) std::memcpy(&b[280 + 40], &nan, 4);
  std::string m = slurp(kFuzzCorpus / "nifti" / "dt16.nii");
  if (m.size() > 345) m[345] = 'x';
  return {{"nan_sform.nii", b}, {"bad_magic.nii", m}};
}
inline std::vector<Seed> handmade_metaimage() {
  return {{"missing_raw.mhd", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = nowhere.raw\n"}};
}
// The review's hand-made meshes.
inline std::vector<Seed> handmade_meshes() {
  return {{"crash.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n"},
          {"loop.ply", "ply\nformat ascii 1.0\nelem"},
          {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n"},
          {"index99.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99\n"},
          {"nan.obj", "v 0 0 0\nv nan 10 0\nv 0 1 0\nf 1 2 3\n"}};
}

}  // namespace rvx::corpus
