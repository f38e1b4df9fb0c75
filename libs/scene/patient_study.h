#pragma once
// Who and which study a volume shows, as its DICOM files say: what a report's annotation names
// and what a derived DICOM series (a Secondary Capture) must carry to join the source study.
// Volumes from NIfTI or MetaImage have none.
#include <string>

namespace rvx {

struct PatientStudy {
  std::string patient_name;  // DICOM PN, e.g. "Doe^Jane"
  std::string patient_id;
  std::string patient_birth_date;  // YYYYMMDD
  std::string patient_sex;
  std::string study_instance_uid;
  std::string study_date;  // YYYYMMDD
  std::string study_time;
  std::string study_id;
  std::string study_description;
  std::string accession_number;
  std::string referring_physician;
  std::string series_instance_uid;  // the source series
  std::string series_description;
  std::string frame_of_reference_uid;
  std::string sop_class_uid;         // of the source images
  std::string sop_instance_uid;      // of the source's first image (for the derivation reference)
  std::string institution_name;
  std::string manufacturer;
};

}  // namespace rvx
