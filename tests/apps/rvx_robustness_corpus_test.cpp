// The robustness corpus: real and hand-made files, each truncated at several lengths and with
// bytes flipped (fixed seeds), run through `rvx info`, `rvx convert` and `rvx render` as separate
// processes. For every file: a correct load (exit 0, an output file, nothing on stderr), or exit 1
// with one line naming the file. Never a signal, a timeout, a sanitizer report, a partial output
// or a leftover temporary file. Each group prints its counts.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kFuzzCorpus = fs::path(RVX_SOURCE_DIR) / "tests/fuzz/corpus";
const std::string kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Seed {
  std::string name;   // file name to write (its extension picks the reader)
  std::string bytes;
};

struct Counts {
  int files = 0, accepted = 0, refused = 0, crashes = 0, hangs = 0;
};

class Corpus {
 public:
  explicit Corpus(const std::string& group)
      : dir_(fs::temp_directory_path() / ("rvx_corpus_" + group + "_" + std::to_string(getpid()))), group_(group) {
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "in");
    fs::create_directories(dir_ / "out");
  }
  ~Corpus() {
    std::cout << "corpus " << group_ << ": " << counts_.files << " files, " << counts_.accepted << " accepted, "
              << counts_.refused << " refused, " << counts_.crashes << " crashes, " << counts_.hangs << " hangs\n";
    fs::remove_all(dir_);
  }

  // The seed, its truncations and its bit flips.
  void run_variants(const Seed& seed, bool mesh) {
    std::vector<std::pair<std::string, std::string>> variants = {{"orig", seed.bytes}};
    const std::size_t n = seed.bytes.size();
    for (std::size_t cut : {std::size_t(1), std::size_t(7), std::size_t(100), std::size_t(350), n / 3, n / 2, n - n / 5, n - 1})
      if (cut > 0 && cut < n) variants.push_back({"cut" + std::to_string(cut), seed.bytes.substr(0, cut)});
    std::mt19937 rng(std::uint32_t(1234 + std::hash<std::string>{}(seed.name) % 1000));
    for (int f = 0; f < 6 && n > 0; ++f) {
      std::string b = seed.bytes;
      const int flips = 1 + f % 3;
      for (int k = 0; k < flips; ++k) b[rng() % n] ^= char(1 << (rng() % 8));
      variants.push_back({"flip" + std::to_string(f), b});
    }
    for (const auto& [tag, bytes] : variants) run_file(tag + "_" + seed.name, bytes, mesh);
  }

  void run_file(const std::string& name, const std::string& bytes, bool mesh) {
    const fs::path in = dir_ / "in" / name;
    std::ofstream(in, std::ios::binary) << bytes;
    ++counts_.files;
    bool ok;
    if (mesh) {
      ok = expect_clean("render --mesh " + in.string() + " --size 24x24 -o " + out("m.png"), in.string(), "m.png");
    } else {
      ok = expect_clean("info " + in.string(), in.string(), "");
      const bool converted = expect_clean("convert " + in.string() + " " + out("v.nii.gz"), in.string(), "v.nii.gz");
      EXPECT_EQ(ok, converted) << name << ": info and convert disagree";
      if (ok) expect_clean("render --volume " + in.string() + " --size 16x16 -o " + out("v.png"), in.string(), "v.png");
    }
    (ok ? counts_.accepted : counts_.refused) += 1;
    fs::remove(in);
  }

 private:
  std::string out(const std::string& n) const { return (dir_ / "out" / n).string(); }

  // Runs rvx; true if it succeeded. Every outcome must be clean.
  bool expect_clean(const std::string& args, const std::string& input, const std::string& output) {
    const std::string err = (dir_ / "stderr.txt").string();
    const std::string cmd = "timeout -s KILL 120 " + std::string(RVX_RVX_EXE) + " " + args + " >/dev/null 2>" + err;
    const int status = std::system(cmd.c_str());
    const std::string text = slurp(err);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == 137 || (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)) {
      ++counts_.hangs;
      ADD_FAILURE() << "hang: rvx " << args;
    } else if (code != 0 && code != 1) {
      ++counts_.crashes;
      ADD_FAILURE() << "crash (status " << status << "): rvx " << args << "\n" << text;
    }
    EXPECT_EQ(text.find("Sanitizer"), std::string::npos) << "rvx " << args << "\n" << text;
    EXPECT_EQ(text.find("runtime error"), std::string::npos) << "rvx " << args << "\n" << text;
    // Nothing but the output may be left; no temporary, no partial file.
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir_ / "out")) left.push_back(e.path().filename().string());
    if (code == 0) {
      EXPECT_TRUE(text.empty()) << "rvx " << args << " succeeded but printed on stderr:\n" << text;
      EXPECT_EQ(left, output.empty() ? std::vector<std::string>{} : std::vector<std::string>{output}) << "rvx " << args;
    } else {
      EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << "rvx " << args << "\n" << text;
      EXPECT_EQ(text.rfind("rvx: ", 0), 0u) << text;
      EXPECT_NE(text.find(input), std::string::npos) << "the message does not name the file: " << text;
      EXPECT_TRUE(left.empty()) << "rvx " << args << " failed but left " << left.front();
    }
    for (const auto& e : fs::directory_iterator(dir_ / "out")) fs::remove(e.path());
    return code == 0;
  }

  fs::path dir_;
  std::string group_;
  Counts counts_;
};

std::vector<Seed> seeds(const std::string& harness, const std::vector<std::string>& names, bool strip_selector = false) {
  std::vector<Seed> out;
  for (const auto& n : names) {
    std::string b = slurp(kFuzzCorpus / harness / n);
    if (b.empty()) continue;
    if (strip_selector) b.erase(0, 1);  // the mesh harness' format byte
    out.push_back({n, b});
  }
  return out;
}

}  // namespace

TEST(RobustnessCorpus, Nifti) {
  Corpus c("nifti");
  for (const auto& s : seeds("nifti", {"dt4.nii", "dt16.nii.gz", "dt2.nii", "dt64.nii", "nan.nii", "multimember.nii.gz", "2d.nii"}))
    c.run_variants(s, false);
  // Hand-made: a NaN in the sform, a corrupt magic.
  std::string b = slurp(kFuzzCorpus / "nifti" / "dt4.nii");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&b[280 + 40], &nan, 4);
  c.run_file("nan_sform.nii", b, false);
  std::string m = slurp(kFuzzCorpus / "nifti" / "dt16.nii");
  m[345] = 'x';
  c.run_file("bad_magic.nii", m, false);
}

TEST(RobustnessCorpus, MetaImage) {
  Corpus c("metaimage");
  for (const auto& s : seeds("metaimage", {"MET_SHORT.mha", "MET_FLOAT_z.mha", "MET_UCHAR.mha", "MET_DOUBLE_z.mha"}))
    c.run_variants(s, false);
  c.run_file("missing_raw.mhd", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = nowhere.raw\n", false);
}

TEST(RobustnessCorpus, Dicom) {
  if (!fs::exists(kPydicom)) GTEST_SKIP() << "python3-pydicom not installed";
  Corpus c("dicom");
  for (const std::string n : {"CT_small.dcm", "MR_small_RLE.dcm", "MR_small_jp2klossless.dcm", "rtdose.dcm", "MR_small_jpeg_ls_lossless.dcm"})
    c.run_variants({n, slurp(kPydicom + "/" + n)}, false);
}

TEST(RobustnessCorpus, Meshes) {
  Corpus c("mesh");
  for (const auto& s : seeds("mesh", {"cube_colours.off", "u.obj", "two.stl", "tri_le.ply", "mesh_with_colors.off", "colored_tetra.ply",
                                      "tetrahedron.off"},
                             true))
    c.run_variants(s, true);
  // The review's hand-made meshes.
  c.run_file("crash.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n", true);
  c.run_file("loop.ply", "ply\nformat ascii 1.0\nelem", true);
  c.run_file("negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", true);
  c.run_file("index99.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99\n", true);
  c.run_file("nan.obj", "v 0 0 0\nv nan 10 0\nv 0 1 0\nf 1 2 3\n", true);
}
