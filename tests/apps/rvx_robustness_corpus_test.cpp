// The robustness corpus: real and hand-made files, each truncated at several lengths and with
// bytes flipped (fixed seeds), run through `rvx info`, `rvx convert` and `rvx render` as separate
// processes. For every file: a correct load (exit 0, an output file, nothing on stderr), or exit 1
// with one line naming the file. Never a signal, a timeout, a sanitizer report, a partial output
// or a leftover temporary file. Each group prints its counts.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "robustness_corpus.h"

namespace {

namespace fs = std::filesystem;
using rvx::corpus::kPydicom;
using rvx::corpus::Seed;
using rvx::corpus::slurp;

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
    for (const auto& [tag, bytes] : rvx::corpus::variants(seed)) run_file(tag + "_" + seed.name, bytes, mesh);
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

}  // namespace

TEST(RobustnessCorpus, Nifti) {
  Corpus c("nifti");
  for (const auto& s : rvx::corpus::nifti_seeds()) c.run_variants(s, false);
  for (const auto& s : rvx::corpus::handmade_nifti()) c.run_file(s.name, s.bytes, false);
}

TEST(RobustnessCorpus, MetaImage) {
  Corpus c("metaimage");
  for (const auto& s : rvx::corpus::metaimage_seeds()) c.run_variants(s, false);
  for (const auto& s : rvx::corpus::handmade_metaimage()) c.run_file(s.name, s.bytes, false);
}

TEST(RobustnessCorpus, Dicom) {
  if (!fs::exists(kPydicom)) GTEST_SKIP() << "python3-pydicom not installed";
  Corpus c("dicom");
  for (const auto& s : rvx::corpus::dicom_seeds()) c.run_variants(s, false);
}

TEST(RobustnessCorpus, Meshes) {
  Corpus c("mesh");
  for (const auto& s : rvx::corpus::mesh_seeds()) c.run_variants(s, true);
  for (const auto& s : rvx::corpus::handmade_meshes()) c.run_file(s.name, s.bytes, true);
}
