// Label tables (own JSON, mricron .txt/.lut), label volumes, and the scene loader's label fields.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/label_table_io.h"
#include "io/label_volume_io.h"
#include "io/scene_loader.h"
#include "io/transfer_function_io.h"
#include "io/volume_io.h"
#include "test_support.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;

class TempDir : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) { return scratch.write(name, text); }
  test::ScratchDir scratch{"rvx_label_io"};
  const fs::path& dir = scratch.path();
};

TEST(LabelTableJson, ReadsColoursVisibilityAndTables) {
  auto t = parse_label_table_json(R"({"opacity_unit_distance_mm": 2,
    "labels": [{"value": 1, "name": "tumour", "rgba": [1, 0.2, 0.1, 0.5]},
               {"value": 2, "name": "bone", "tf": "ct-bone"},
               {"value": 3, "tf": {"points": [{"value": 0, "rgba": [0,0,0,0]}, {"value": 9, "rgba": [1,1,1,1]}]}},
               {"value": 4, "tf": "scene"},
               {"value": 5, "visible": false}]})", "t.json");
  ASSERT_TRUE(t.ok()) << t.error();
  EXPECT_EQ(t->opacity_unit_distance_mm, 2.0);
  ASSERT_EQ(t->labels.size(), 5u);
  EXPECT_EQ(t->find(1)->name, "tumour");
  EXPECT_EQ(t->find(1)->rgba, glm::vec4(1.f, 0.2f, 0.1f, 0.5f));
  ASSERT_TRUE(t->find(2)->transfer_function);
  EXPECT_EQ(t->find(2)->transfer_function->points.front().value, 150.0);
  EXPECT_EQ(t->find(3)->transfer_function->points.size(), 2u);
  EXPECT_EQ(t->find(3)->name, "label 3");
  EXPECT_TRUE(t->find(4)->use_scene_table);
  EXPECT_FALSE(t->find(5)->visible);
}

TEST(LabelTableJson, BadInputNamesTheProblem) {
  auto e = [](const std::string& text) {
    auto t = parse_label_table_json(text, "bad.json");
    EXPECT_FALSE(t.ok()) << text;
    return t.ok() ? std::string() : t.error();
  };
  EXPECT_NE(e("{").find("bad.json: not valid JSON"), std::string::npos);
  EXPECT_NE(e(R"({"points": []})").find("\"labels\""), std::string::npos);
  EXPECT_NE(e(R"({"labels": [{"value": -1}]})").find("not an integer"), std::string::npos);
  EXPECT_NE(e(R"({"labels": [{"value": 1.5}]})").find("not an integer"), std::string::npos);
  EXPECT_NE(e(R"({"labels": [{"value": 1, "tf": "nope"}]})").find("unknown preset 'nope'"), std::string::npos);
  EXPECT_NE(e(R"({"labels": [{"value": 1, "rgba": [1, 2, 0, 0]}]})").find("outside 0..1"), std::string::npos);
  EXPECT_NE(e(R"({"labels": [{"value": 1}, {"value": 1}]})").find("listed twice"), std::string::npos);
  EXPECT_NE(e(R"({"labels": [{"value": 1, "rgba": [1, 0]}]})").find("4 numbers"), std::string::npos);
}

TEST(MricronText, ReadsSpaceAndTabSeparatedLinesWithCrlf) {
  auto t = parse_mricron_text("0\tUnclassified\r\n1 Precentral_L 2001\r\n\r\n17\tThing_(x)\n", "a.txt", 0.2f);
  ASSERT_TRUE(t.ok()) << t.error();
  ASSERT_EQ(t->labels.size(), 3u);
  EXPECT_FALSE(t->find(0)->visible);
  EXPECT_EQ(t->find(1)->name, "Precentral_L");
  EXPECT_EQ(t->find(17)->name, "Thing_(x)");
  EXPECT_EQ(t->find(17)->rgba.a, 0.2f);
  auto bad = parse_mricron_text("1 a\nx y\n", "a.txt");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("a.txt: line 2"), std::string::npos);
  EXPECT_FALSE(parse_mricron_text("\n\n", "e.txt").ok());
}

TEST(MricronLut, PlanarRgbByLabelValue) {
  std::string bytes(768, '\0');
  bytes[3] = char(255);        // red of label 3
  bytes[256 + 3] = char(128);  // green of label 3
  bytes[512 + 4] = char(51);   // blue of label 4
  LabelTable t;
  ASSERT_TRUE(apply_mricron_lut(bytes, "x.lut", t, 0.3f).ok());
  ASSERT_EQ(t.labels.size(), 255u);
  EXPECT_EQ(t.find(3)->rgba, glm::vec4(1.f, 128.f / 255.f, 0.f, 0.3f));
  EXPECT_EQ(t.find(4)->rgba, glm::vec4(0.f, 0.f, 0.2f, 0.3f));
  auto short_lut = apply_mricron_lut(std::string(700, '\0'), "y.lut", t);
  ASSERT_FALSE(short_lut.ok());
  EXPECT_NE(short_lut.error().find("y.lut: expected a 768-byte"), std::string::npos);
}

TEST(MricronAtlas, AalTextAndLutFromMricronData) {
  const std::string txt = "/usr/share/mricron/templates/aal.nii.txt";
  const std::string lut = "/usr/share/mricron/templates/aal.nii.lut";
  ASSERT_TRUE(fs::exists(txt) && fs::exists(lut)) << "mricron-data is installed by packaging/install-deps.sh";
  auto t = read_label_table(txt);
  ASSERT_TRUE(t.ok()) << t.error();
  EXPECT_EQ(t->labels.size(), 116u);
  EXPECT_EQ(t->find(1)->name, "Precentral_L");
  EXPECT_EQ(t->find(116)->name, "Vermis_10");
  std::ifstream in(lut, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ(bytes.size(), 768u);
  for (int l : {1, 57, 116}) {
    const glm::vec4 c = t->find(Label(l))->rgba;
    EXPECT_EQ(c.r, float(static_cast<unsigned char>(bytes[l])) / 255.f) << l;
    EXPECT_EQ(c.g, float(static_cast<unsigned char>(bytes[256 + l])) / 255.f) << l;
    EXPECT_EQ(c.b, float(static_cast<unsigned char>(bytes[512 + l])) / 255.f) << l;
  }
}

TEST(LabelTableFile, UnsupportedAndMissing) {
  auto a = read_label_table("/nonexistent/t.json");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().find("/nonexistent/t.json: file not found"), std::string::npos);
  auto b = read_label_table("t.csv");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().find("unsupported label table format"), std::string::npos);
}

TEST(TransferFunctionJson, SeparateColorAndOpacityLists) {
  auto tf = parse_transfer_function(R"({"color": [{"value": 0, "rgb": [0,0,0]}, {"value": 100, "rgb": [1,1,1]}],
                                        "opacity": [{"value": 50, "alpha": 0}, {"value": 100, "alpha": 0.4}]})", "c.json");
  ASSERT_TRUE(tf.ok()) << tf.error();
  EXPECT_NEAR(tf->evaluate(75).r, 0.75f, 1e-6);
  EXPECT_NEAR(tf->evaluate(75).a, 0.2f, 1e-6);
  EXPECT_EQ(tf->evaluate(25).a, 0.f);
  auto both = parse_transfer_function(R"({"points": [], "opacity": []})", "d.json");
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.error().find("not both"), std::string::npos);
  auto bad_rgb = parse_transfer_function(R"({"color": [{"value": 0, "rgb": [0,0]}]})", "e.json");
  ASSERT_FALSE(bad_rgb.ok());
  EXPECT_NE(bad_rgb.error().find("3 numbers"), std::string::npos);
}

// A 20^3 intensity volume (1 mm, origin 0) and a 10^3 label volume (2 mm, shifted by 2 mm).
class LoaderTest : public TempDir {
 protected:
  void make_files(bool float_labels = false, float bad_value = 0.f) {
    Volume v;
    v.geometry.dims = {20, 20, 20};
    v.voxels = std::vector<std::int16_t>(v.geometry.voxel_count(), 100);
    volume = (dir / "ct.nii.gz").string();
    ASSERT_TRUE(write_volume_file(volume, v).ok());
    Volume l;
    l.geometry.dims = {10, 10, 10};
    l.geometry.spacing_mm = {2.0, 2.0, 2.0};
    l.geometry.origin_mm = {2.0, 0.0, 0.0};
    if (float_labels) {
      std::vector<float> f(l.geometry.voxel_count(), 1.f);
      f[5] = bad_value;
      l.voxels = f;
    } else {
      std::vector<std::uint8_t> u(l.geometry.voxel_count(), 0);
      for (int k = 0; k < 10; ++k)
        for (int j = 0; j < 10; ++j)
          for (int i = 0; i < 10; ++i) u[l.geometry.linear_index(i, j, k)] = std::uint8_t(i < 5 ? 1 : 2);
      l.voxels = u;
    }
    labels = (dir / "seg.nii.gz").string();
    ASSERT_TRUE(write_volume_file(labels, l).ok());
  }
  std::string volume, labels;
};

TEST_F(LoaderTest, LabelsResampledOntoTheVolumeGrid) {
  make_files();
  SceneRequest r;
  r.volume_path = volume;
  r.labels_path = labels;
  auto scene = load_scene(r);
  ASSERT_TRUE(scene.ok()) << scene.error();
  ASSERT_TRUE(scene->labels);
  EXPECT_EQ(scene->labels->geometry.dims, glm::ivec3(20));
  // World x = i mm; label voxel index (x - 2) / 2, nearest; label 1 below index 5 (x < 11).
  EXPECT_EQ(scene->labels->at(0, 3, 3), 0);   // x = 0: left of the label grid's box [1, 21]
  EXPECT_EQ(scene->labels->at(1, 3, 3), 1);   // x = 1: index -0.5, rounds to 0
  EXPECT_EQ(scene->labels->at(10, 3, 3), 1);  // index 4
  EXPECT_EQ(scene->labels->at(11, 3, 3), 2);  // index 4.5 rounds to 5
  EXPECT_EQ(scene->labels->at(19, 3, 3), 2);
  // No table given: a default one with both labels visible.
  ASSERT_NE(scene->labels->table.find(1), nullptr);
  ASSERT_NE(scene->labels->table.find(2), nullptr);

  const std::string table = write("t.json", R"({"labels": [{"value": 2, "rgba": [1,0,0,0.5]}]})");
  r.label_table_path = table;
  scene = load_scene(r);
  ASSERT_TRUE(scene.ok()) << scene.error();
  EXPECT_EQ(scene->labels->table.labels.size(), 1u);
}

TEST_F(LoaderTest, SiblingMricronTextIsUsedWhenNoTableIsGiven) {
  make_files();
  write("seg.nii.txt", "1 Left\n2 Right\n");
  SceneRequest r;
  r.volume_path = volume;
  r.labels_path = labels;
  auto scene = load_scene(r);
  ASSERT_TRUE(scene.ok()) << scene.error();
  EXPECT_EQ(scene->labels->table.find(2)->name, "Right");
}

TEST_F(LoaderTest, BadLabelInput) {
  make_files(true, 1.5f);
  auto lv = read_label_volume(labels);
  ASSERT_FALSE(lv.ok());
  EXPECT_NE(lv.error().find(labels + ": not a label volume (voxel value 1.5"), std::string::npos);
  SceneRequest r;
  r.labels_path = labels;
  r.demo = false;
  auto no_volume = load_scene(r);
  ASSERT_FALSE(no_volume.ok());
  EXPECT_NE(no_volume.error().find("needs an intensity volume"), std::string::npos);
  SceneRequest t;
  t.demo = true;
  t.label_table_path = "x.json";
  auto table_alone = load_scene(t);
  ASSERT_FALSE(table_alone.ok());
  // The loader names the field; the command line names its flag (ClassifyCli tests).
  EXPECT_EQ(table_alone.error_value().field, "label_table_path");
  EXPECT_NE(table_alone.error().find("label_table_path: needs a label volume"), std::string::npos);
  auto missing = read_label_volume((dir / "none.nii.gz").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("file not found"), std::string::npos);
}

TEST_F(LoaderTest, PresetsAndWindowLevel) {
  make_files();
  SceneRequest r;
  r.volume_path = volume;
  r.transfer_function_path = "ct-bone";
  auto scene = load_scene(r);
  ASSERT_TRUE(scene.ok()) << scene.error();
  EXPECT_EQ(scene->transfer_function.points.front().value, 150.0);
  r.window = 200.0;
  r.level = 1000.0;
  scene = load_scene(r);
  ASSERT_TRUE(scene.ok());
  EXPECT_DOUBLE_EQ(scene->transfer_function.points.front().value, 900.0);
  EXPECT_DOUBLE_EQ(scene->transfer_function.points.back().value, 1100.0);
  r.transfer_function_path.clear();  // automatic table: window/level gives a greyscale ramp
  scene = load_scene(r);
  ASSERT_TRUE(scene.ok());
  ASSERT_EQ(scene->transfer_function.points.size(), 2u);
  EXPECT_EQ(scene->transfer_function.evaluate(1100.0), glm::vec4(1.f));
  r.transfer_function_path = "ct-bones";
  auto typo = load_scene(r);
  ASSERT_FALSE(typo.ok());
  EXPECT_NE(typo.error().find("'ct-bones' is neither a preset (ct-bone,"), std::string::npos);
}

}  // namespace
}  // namespace rvx
