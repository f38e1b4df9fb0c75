#include "io/secondary_capture.h"

#include <dcmtk/config/osconfig.h>  // must come first
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/oflog/oflog.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <mutex>

#include "io/atomic_file.h"
#include "scene/orientation.h"

namespace rvx {
namespace {

std::string new_uid(const char* root) {
  char buf[100];
  dcmGenerateUniqueIdentifier(buf, root);
  return buf;
}

bool is_ascii(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
}

// Local date and time as DICOM DA (YYYYMMDD) and TM (HHMMSS).
std::pair<std::string, std::string> now_da_tm() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm local{};
  localtime_r(&t, &local);
  char date[16], time[16];
  std::strftime(date, sizeof date, "%Y%m%d", &local);
  std::strftime(time, sizeof time, "%H%M%S", &local);
  return {date, time};
}

}  // namespace

SecondaryCaptureInfo secondary_capture_info(const SceneDescription& description, const Volume* volume) {
  SecondaryCaptureInfo info;
  if (volume) info.source = volume->patient_study;
  info.derivation_description = rendering_summary(description);
  const ViewOrientation o = view_orientation(description.camera, DirectionLetters::dicom);
  info.row_direction = o.right;
  info.column_direction = o.bottom;
  return info;
}

Status write_secondary_capture_file(const std::string& file_path, const Rgb8Image& image,
                                    const SecondaryCaptureInfo& info, const std::string& path) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { OFLog::configure(OFLogger::OFF_LOG_LEVEL); });
  if (image.width <= 0 || image.height <= 0 || image.width > 65535 || image.height > 65535 ||
      image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3)
    return Error{path + ": image of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                 " pixels cannot be stored"};
  const PatientStudy src = info.source.value_or(PatientStudy{});
  const std::string patient_name = info.patient_name.empty() ? src.patient_name : info.patient_name;
  const std::string patient_id = info.patient_id.empty() ? src.patient_id : info.patient_id;
  const auto [date, time] = now_da_tm();

  DcmFileFormat file;
  DcmDataset* ds = file.getDataset();
  bool ok = true;
  auto put = [&](const DcmTagKey& key, const std::string& value) {
    ok = ok && ds->putAndInsertOFStringArray(key, value.c_str()).good();
  };
  auto put_u16 = [&](const DcmTagKey& key, Uint16 value) { ok = ok && ds->putAndInsertUint16(key, value).good(); };

  // SOP Common
  const std::string text = patient_name + patient_id + info.series_description + info.derivation_description +
                           src.study_description + src.referring_physician + src.institution_name;
  if (!is_ascii(text)) put(DCM_SpecificCharacterSet, "ISO_IR 192");  // UTF-8
  put(DCM_SOPClassUID, UID_SecondaryCaptureImageStorage);
  const std::string sop_uid = new_uid(SITE_INSTANCE_UID_ROOT);
  put(DCM_SOPInstanceUID, sop_uid);
  put(DCM_InstanceCreationDate, date);
  put(DCM_InstanceCreationTime, time);
  // Patient
  put(DCM_PatientName, patient_name);
  put(DCM_PatientID, patient_id);
  put(DCM_PatientBirthDate, src.patient_birth_date);
  put(DCM_PatientSex, src.patient_sex);
  // General Study: the source's, or a new one
  put(DCM_StudyInstanceUID, src.study_instance_uid.empty() ? new_uid(SITE_STUDY_UID_ROOT) : src.study_instance_uid);
  put(DCM_StudyDate, src.study_date);
  put(DCM_StudyTime, src.study_time);
  put(DCM_ReferringPhysicianName, src.referring_physician);
  put(DCM_StudyID, src.study_id);
  put(DCM_AccessionNumber, src.accession_number);
  if (!src.study_description.empty()) put(DCM_StudyDescription, src.study_description);
  // General Series: new
  put(DCM_Modality, "OT");
  put(DCM_SeriesInstanceUID, new_uid(SITE_SERIES_UID_ROOT));
  put(DCM_SeriesNumber, std::to_string(info.series_number));
  put(DCM_SeriesDescription, info.series_description);
  put(DCM_SeriesDate, date);
  put(DCM_SeriesTime, time);
  // Type 2C (for paired body parts); a rendering of the whole scene has none to state.
  put(DCM_Laterality, "");
  // Frame of reference is not claimed: a projection has no patient-space pixel positions.
  // General Equipment and SC Equipment
  put(DCM_Manufacturer, "RenderVox");
  put(DCM_ConversionType, "WSD");
  put(DCM_SecondaryCaptureDeviceManufacturer, "RenderVox");
  put(DCM_SecondaryCaptureDeviceManufacturerModelName, "RenderVox hybrid ray caster");
  put(DCM_DateOfSecondaryCapture, date);
  put(DCM_TimeOfSecondaryCapture, time);
  if (!src.institution_name.empty()) put(DCM_InstitutionName, src.institution_name);
  // General Image
  put(DCM_InstanceNumber, "1");
  put(DCM_ContentDate, date);
  put(DCM_ContentTime, time);
  put(DCM_ImageType, "DERIVED\\SECONDARY");
  put(DCM_PatientOrientation, info.row_direction.empty() || info.column_direction.empty()
                                  ? std::string()
                                  : info.row_direction + "\\" + info.column_direction);
  if (!info.derivation_description.empty())
    put(DCM_DerivationDescription, info.derivation_description.substr(0, 1024));
  put(DCM_BurnedInAnnotation, info.burned_in_annotation ? "YES" : "NO");
  put(DCM_LossyImageCompression, "00");
  if (!src.sop_class_uid.empty() && !src.sop_instance_uid.empty()) {
    DcmItem* item = nullptr;
    if (ds->findOrCreateSequenceItem(DCM_SourceImageSequence, item, -2).good() && item) {
      ok = ok && item->putAndInsertString(DCM_ReferencedSOPClassUID, src.sop_class_uid.c_str()).good();
      ok = ok && item->putAndInsertString(DCM_ReferencedSOPInstanceUID, src.sop_instance_uid.c_str()).good();
    } else {
      ok = false;
    }
  }
  // Image Pixel: 8-bit RGB, colour-by-pixel
  put_u16(DCM_SamplesPerPixel, 3);
  put(DCM_PhotometricInterpretation, "RGB");
  put_u16(DCM_PlanarConfiguration, 0);
  put_u16(DCM_Rows, Uint16(image.height));
  put_u16(DCM_Columns, Uint16(image.width));
  put_u16(DCM_BitsAllocated, 8);
  put_u16(DCM_BitsStored, 8);
  put_u16(DCM_HighBit, 7);
  put_u16(DCM_PixelRepresentation, 0);
  ok = ok && ds->putAndInsertUint8Array(DCM_PixelData, image.rgb.data(), unsigned(image.rgb.size())).good();
  if (!ok) return Error{path + ": cannot build the DICOM data set"};

  const OFCondition st = file.saveFile(file_path.c_str(), EXS_LittleEndianExplicit);
  if (st.bad()) return Error{path + ": cannot write DICOM (" + std::string(st.text()) + ")"};
  return Ok{};
}

Status write_secondary_capture(const std::string& path, const Rgb8Image& image, const SecondaryCaptureInfo& info) {
  return write_atomically(
      path, [&](const std::string& temp) { return write_secondary_capture_file(temp, image, info, path); });
}

}  // namespace rvx
