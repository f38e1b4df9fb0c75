// The robustness corpus (tests/robustness_corpus.h) in one process: every file through the
// readers and the caster as `rvx info`, `convert` and `render` use them (read_volume, then
// write_volume_file and a read back, then load_scene and a 16x16 render; meshes through
// load_scene and a 24x24 render), and the RT corpus through read_rt_plan / read_rt_struct.
// This is the corpus run the sanitizer stage of .ci/run does (label sanitize): rvx itself links
// the benches' library, too costly to build with the sanitizers there. For every file: a load
// that converts, reads back with the same grid and renders, or an error of one line naming the
// file; no file left but the output.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "io/rt_plan.h"
#include "io/rt_struct.h"
#include "io/scene_loader.h"
#include "io/volume_io.h"
#include "render/caster.h"
#include "robustness_corpus.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using rvx::corpus::Seed;

enum class Kind { volume, mesh, rt_plan, rt_struct };

class InProcessCorpus {
 public:
  explicit InProcessCorpus(const std::string& group) : dir_("corpus_" + group), group_(group) {
    fs::create_directories(dir_.path() / "in");
    fs::create_directories(dir_.path() / "out");
  }
  ~InProcessCorpus() {
    std::cout << "in-process corpus " << group_ << ": " << files_ << " files, " << accepted_ << " accepted, "
              << files_ - accepted_ << " refused\n";
  }

  void run_variants(const Seed& seed, Kind kind) {
    for (const auto& [tag, bytes] : rvx::corpus::variants(seed)) run_file(tag + "_" + seed.name, bytes, kind);
  }

  void run_file(const std::string& name, const std::string& bytes, Kind kind) {
    const std::string in = (dir_.path() / "in" / name).string();
    std::ofstream(in, std::ios::binary) << bytes;
    ++files_;
    const std::string error = run(in, kind);
    if (error.empty()) {
      ++accepted_;
    } else {
      EXPECT_EQ(error.find('\n'), std::string::npos) << name << ": more than one line:\n" << error;
      EXPECT_NE(error.find(in), std::string::npos) << name << ": the message does not name the file: " << error;
    }
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir_.path() / "out")) left.push_back(e.path().filename().string());
    const std::vector<std::string> expected = error.empty() && kind == Kind::volume ? std::vector<std::string>{"v.nii.gz"}
                                                                                   : std::vector<std::string>{};
    EXPECT_EQ(left, expected) << name << (error.empty() ? " (accepted)" : ": " + error);
    fs::remove_all(dir_.path() / "out");
    fs::create_directories(dir_.path() / "out");
    fs::remove(in);
  }

 private:
  // Empty when the file was accepted; the reader's message otherwise.
  std::string run(const std::string& in, Kind kind) {
    switch (kind) {
      case Kind::rt_plan: {
        auto plan = rvx::read_rt_plan(in);
        if (!plan) return plan.error();
        EXPECT_FALSE(plan->beams.empty());
        EXPECT_FALSE(rvx::rt_plan_json(*plan).empty());
        return {};
      }
      case Kind::rt_struct: {
        auto set = rvx::read_rt_struct(in);
        if (!set) return set.error();
        EXPECT_FALSE(set->rois.empty());
        return {};
      }
      case Kind::volume: {
        auto volume = rvx::read_volume(in);
        if (!volume) return volume.error();
        const std::string out = (dir_.path() / "out" / "v.nii.gz").string();
        const auto written = rvx::write_volume_file(out, *volume);
        EXPECT_TRUE(written) << in << ": " << (written ? "" : written.error());
        auto back = rvx::read_volume_file(out);
        EXPECT_TRUE(back) << in << ": " << (back ? "" : back.error());
        if (back) {
          EXPECT_EQ(back->geometry.dims, volume->geometry.dims) << in;
        }
        rvx::SceneRequest request;
        request.volume_path = in;
        render(request, 16, in);
        return {};
      }
      case Kind::mesh: {
        rvx::SceneRequest request;
        request.meshes.push_back({in, {}, {}, {}});
        return render(request, 24, in, /*may_refuse=*/true);
      }
    }
    return {};
  }

  // Loads and renders the request; a volume that was read must load and render too.
  std::string render(const rvx::SceneRequest& request, int size, const std::string& in, bool may_refuse = false) {
    auto scene = rvx::load_scene(request);
    if (!scene) {
      EXPECT_TRUE(may_refuse) << in << ": read but not loaded: " << scene.error();
      return scene.error();
    }
    rvx::Camera camera;
    camera.width = camera.height = size;
    camera.azimuth_deg = 30.0;
    camera.elevation_deg = 20.0;
    rvx::Image image;
    auto stats = rvx::render(*scene, camera, rvx::RenderSettings{}, image);
    EXPECT_TRUE(stats) << in << ": loaded but not rendered: " << (stats ? "" : stats.error());
    return {};
  }

  rvx::test::ScratchDir dir_;
  std::string group_;
  int files_ = 0, accepted_ = 0;
};

}  // namespace

TEST(ReaderCorpus, Nifti) {
  InProcessCorpus c("nifti");
  for (const auto& s : rvx::corpus::nifti_seeds()) c.run_variants(s, Kind::volume);
  for (const auto& s : rvx::corpus::handmade_nifti()) c.run_file(s.name, s.bytes, Kind::volume);
}

TEST(ReaderCorpus, MetaImage) {
  InProcessCorpus c("metaimage");
  for (const auto& s : rvx::corpus::metaimage_seeds()) c.run_variants(s, Kind::volume);
  for (const auto& s : rvx::corpus::handmade_metaimage()) c.run_file(s.name, s.bytes, Kind::volume);
}

TEST(ReaderCorpus, Dicom) {
  if (!fs::exists(rvx::corpus::kPydicom)) GTEST_SKIP() << "python3-pydicom not installed";
  InProcessCorpus c("dicom");
  for (const auto& s : rvx::corpus::dicom_seeds()) c.run_variants(s, Kind::volume);
}

TEST(ReaderCorpus, Meshes) {
  InProcessCorpus c("mesh");
  for (const auto& s : rvx::corpus::mesh_seeds()) c.run_variants(s, Kind::mesh);
  for (const auto& s : rvx::corpus::handmade_meshes()) c.run_file(s.name, s.bytes, Kind::mesh);
}

TEST(ReaderCorpus, RtPlansAndStructureSets) {
  InProcessCorpus plans("rt_plan");
  for (const auto& s : rvx::corpus::rt_plan_seeds()) plans.run_variants(s, Kind::rt_plan);
  InProcessCorpus structs("rt_struct");
  for (const auto& s : rvx::corpus::rt_struct_seeds()) structs.run_variants(s, Kind::rt_struct);
}
