// DICOM Secondary Capture of a rendering: the source's patient and study, new series and
// instance, valid per dciodvfy (dicom3tools) when it is installed.
#include <gtest/gtest.h>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "io/secondary_capture.h"
#include "io/volume_io.h"
#include "test_support.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;
constexpr const char* kCtSmall = "/usr/lib/python3/dist-packages/pydicom/data/test_files/CT_small.dcm";

std::string tag(DcmDataset* ds, const DcmTagKey& key) {
  OFString v;
  ds->findAndGetOFStringArray(key, v);
  return v.c_str();
}

Rgb8Image gradient(int w, int h) {
  Rgb8Image img{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) img.rgb[(std::size_t(y) * w + x) * 3 + c] = std::uint8_t((x * (c + 1) + y) % 256);
  return img;
}

// dciodvfy's findings of one kind ("Error", "Warning"), or nullopt when the tool is not installed.
std::optional<std::vector<std::string>> dciodvfy(const std::string& file, const std::string& kind) {
  if (std::system("command -v dciodvfy >/dev/null 2>&1") != 0) return std::nullopt;
  const std::string cmd = "dciodvfy -new " + file + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::vector<std::string> found;
  char line[4096];
  while (pipe && fgets(line, sizeof line, pipe.get()))
    if (std::string(line).rfind(kind, 0) == 0) found.emplace_back(line);
  return found;
}

class SecondaryCapture : public ::testing::Test {
 protected:
  test::ScratchDir scratch_{"rvx_sc"};
  const fs::path dir_ = scratch_.path();
};

TEST_F(SecondaryCapture, JoinsTheSourceStudyAsANewSeries) {
  if (!fs::exists(kCtSmall)) GTEST_SKIP() << kCtSmall << " not installed (python3-pydicom)";
  auto ct = read_volume(kCtSmall);
  ASSERT_TRUE(ct.ok()) << ct.error();
  ASSERT_TRUE(ct->patient_study.has_value());
  const PatientStudy src = *ct->patient_study;
  EXPECT_FALSE(src.study_instance_uid.empty());

  SceneDescription d;
  d.volume_path = kCtSmall;
  d.camera.azimuth_deg = 0.0;  // anterior: rows run toward the patient's left, columns to the feet
  const std::string out = (dir_ / "render.dcm").string();
  const Rgb8Image image = gradient(64, 48);
  const auto status = write_secondary_capture(out, image, secondary_capture_info(d, &*ct));
  ASSERT_TRUE(status.ok()) << status.error();

  DcmFileFormat ff;
  ASSERT_TRUE(ff.loadFile(out.c_str()).good());
  DcmDataset* ds = ff.getDataset();
  EXPECT_EQ(tag(ds, DCM_SOPClassUID), UID_SecondaryCaptureImageStorage);
  EXPECT_EQ(tag(ds, DCM_PatientID), src.patient_id);
  EXPECT_EQ(tag(ds, DCM_PatientName), src.patient_name);
  EXPECT_EQ(tag(ds, DCM_StudyInstanceUID), src.study_instance_uid);
  EXPECT_NE(tag(ds, DCM_SeriesInstanceUID), src.series_instance_uid);
  EXPECT_NE(tag(ds, DCM_SOPInstanceUID), src.sop_instance_uid);
  EXPECT_EQ(tag(ds, DCM_ConversionType), "WSD");
  EXPECT_EQ(tag(ds, DCM_ImageType), "DERIVED\\SECONDARY");
  EXPECT_EQ(tag(ds, DCM_PatientOrientation), "L\\F");
  EXPECT_NE(tag(ds, DCM_DerivationDescription).find("classification"), std::string::npos);
  EXPECT_EQ(tag(ds, DCM_PhotometricInterpretation), "RGB");
  Uint16 rows = 0, cols = 0;
  ds->findAndGetUint16(DCM_Rows, rows);
  ds->findAndGetUint16(DCM_Columns, cols);
  EXPECT_EQ(rows, 48);
  EXPECT_EQ(cols, 64);
  const Uint8* pixels = nullptr;
  unsigned long count = 0;
  ASSERT_TRUE(ds->findAndGetUint8Array(DCM_PixelData, pixels, &count).good());
  ASSERT_EQ(count, image.rgb.size());
  EXPECT_TRUE(std::equal(image.rgb.begin(), image.rgb.end(), pixels));
  DcmItem* ref = nullptr;
  ASSERT_TRUE(ds->findAndGetSequenceItem(DCM_SourceImageSequence, ref, 0).good());
  OFString ref_uid;
  ref->findAndGetOFString(DCM_ReferencedSOPInstanceUID, ref_uid);
  EXPECT_EQ(ref_uid.c_str(), src.sop_instance_uid);

  const auto errors = dciodvfy(out, "Error");
  if (!errors) GTEST_SKIP() << "dciodvfy (dicom3tools) not installed: the file was not validated";
  std::ostringstream all;
  for (const auto& e : *errors) all << e;
  EXPECT_TRUE(errors->empty()) << all.str();
}

TEST_F(SecondaryCapture, WithoutADicomSourceStartsAStudy) {
  SceneDescription d;
  d.demo = true;
  const std::string out = (dir_ / "demo.dcm").string();
  SecondaryCaptureInfo info = secondary_capture_info(d, nullptr);
  info.patient_name = "Anonymous";
  info.patient_id = "RVX-0001";
  ASSERT_TRUE(write_secondary_capture(out, gradient(17, 9), info).ok());
  DcmFileFormat ff;
  ASSERT_TRUE(ff.loadFile(out.c_str()).good());
  EXPECT_EQ(tag(ff.getDataset(), DCM_PatientID), "RVX-0001");
  EXPECT_FALSE(tag(ff.getDataset(), DCM_StudyInstanceUID).empty());
  if (const auto errors = dciodvfy(out, "Error")) {
    EXPECT_TRUE(errors->empty()) << (errors->empty() ? "" : (*errors)[0]);
  }
}

TEST_F(SecondaryCapture, BadInputWritesNothing) {
  const std::string out = (dir_ / "bad.dcm").string();
  const auto st = write_secondary_capture(out, Rgb8Image{4, 4, std::vector<std::uint8_t>(10)}, {});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.error().find(out), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(write_secondary_capture((dir_ / "no/such/folder.dcm").string(), gradient(4, 4), {}).ok());
}

}  // namespace
}  // namespace rvx
