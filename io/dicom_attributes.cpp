#include "io/dicom_attributes.h"

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcvr.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>
#include <dcmtk/oflog/oflog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace rvx::dicom {

void init_dcmtk() {
  static std::once_flag once;
  std::call_once(once, [] {
    OFLog::configure(OFLogger::OFF_LOG_LEVEL);
    // Explicit-VR files rewritten by tools that did not know a tag carry it as UN (pydicom's
    // rtdose_rle.dcm): read such values by their dictionary VR.
    dcmEnableUnknownVRConversion.set(OFTrue);
    DJDecoderRegistration::registerCodecs();
    DJLSDecoderRegistration::registerCodecs();
    DcmRLEDecoderRegistration::registerCodecs();
  });
}

namespace {

bool valid_utf8(const std::string& in) {
  for (std::size_t i = 0; i < in.size();) {
    const unsigned char c = static_cast<unsigned char>(in[i]);
    const std::size_t extra = c < 0x80 ? 0 : (c & 0xe0) == 0xc0 ? 1 : (c & 0xf0) == 0xe0 ? 2 : (c & 0xf8) == 0xf0 ? 3 : 9;
    if (extra == 9 || i + extra >= in.size() + (extra == 0)) return false;
    for (std::size_t k = 1; k <= extra; ++k)
      if ((static_cast<unsigned char>(in[i + k]) & 0xc0) != 0x80) return false;
    i += extra + 1;
  }
  return true;
}

}  // namespace

std::string to_utf8(const std::string& in) {
  if (valid_utf8(in)) return in;
  std::string out;
  for (unsigned char c : in) {
    if (c < 0x80) out += char(c);
    else out += char(0xc0 | (c >> 6)), out += char(0x80 | (c & 0x3f));
  }
  return out;
}

std::string get_string(DcmItem* item, const DcmTagKey& key) {
  OFString s;
  if (item && item->findAndGetOFStringArray(key, s).good()) {
    std::string r = s.c_str();
    while (!r.empty() && (r.back() == ' ' || r.back() == '\0')) r.pop_back();
    return to_utf8(r);
  }
  return {};
}

bool get_doubles(DcmItem* item, const DcmTagKey& key, double* out, int n) {
  // DCMTK zeroes the output on failure; keep the caller's default instead.
  if (!item) return false;
  double tmp[16];
  for (int i = 0; i < n && i < 16; ++i)
    if (item->findAndGetFloat64(key, tmp[i], i).bad() || !std::isfinite(tmp[i])) return false;
  std::copy(tmp, tmp + std::min(n, 16), out);
  return true;
}

bool get_double(DcmItem* item, const DcmTagKey& key, double& out) { return get_doubles(item, key, &out, 1); }

int get_int(DcmItem* item, const DcmTagKey& key, int fallback) {
  Sint32 v;
  if (item && item->findAndGetSint32(key, v).good()) return int(v);
  Uint16 u;
  if (item && item->findAndGetUint16(key, u).good()) return int(u);
  return fallback;
}

bool has_bad_int(DcmItem* item, const DcmTagKey& key) {
  if (!item || !item->tagExistsWithValue(key)) return false;
  const std::string text = get_string(item, key);
  if (!text.empty() && text.find_first_not_of("0123456789+- ") != std::string::npos) return true;
  Sint32 v;
  if (item->findAndGetSint32(key, v).good()) return false;
  Uint16 u;
  return item->findAndGetUint16(key, u).bad();
}

DcmItem* sequence_item(DcmItem* item, const DcmTagKey& seq, int index) {
  DcmItem* out = nullptr;
  if (item && item->findAndGetSequenceItem(seq, out, index).good()) return out;
  return nullptr;
}

std::optional<std::vector<double>> parse_decimals(const std::string& text) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\\', start);
    if (end == std::string::npos) end = text.size();
    std::string value = text.substr(start, end - start);
    const auto first = value.find_first_not_of(' '), last = value.find_last_not_of(" \0");
    value = first == std::string::npos ? std::string() : value.substr(first, last - first + 1);
    if (value.empty()) return std::nullopt;
    char* stop = nullptr;
    const double v = std::strtod(value.c_str(), &stop);
    if (stop != value.c_str() + value.size()) return std::nullopt;
    values.push_back(v);
    start = end + 1;
  }
  return values;
}

std::string trimmed(const OFString& value) {
  std::string r = to_utf8(value.c_str());
  while (!r.empty() && (r.back() == ' ' || r.back() == '\0')) r.pop_back();
  while (!r.empty() && r.front() == ' ') r.erase(r.begin());
  return r;
}

namespace {

// What a DICOM object is, for the message that refuses it.
std::string what_it_is(const std::string& modality, const std::string& sop_class) {
  if (sop_class == UID_RTIonPlanStorage) return "an RT Ion Plan (proton/ion plans are not supported)";
  if (modality == "RTPLAN" || sop_class == UID_RTPlanStorage) return "an RT Plan (RTPLAN)";
  if (modality == "RTSTRUCT" || sop_class == UID_RTStructureSetStorage) return "an RT Structure Set (RTSTRUCT)";
  if (modality == "RTDOSE" || sop_class == UID_RTDoseStorage) return "an RT Dose (RTDOSE)";
  if (modality == "RTIMAGE") return "an RT Image (RTIMAGE)";
  if (!modality.empty()) return "a " + modality + " object";
  return "a DICOM object without SOP Class UID or Modality";
}

}  // namespace

Result<std::unique_ptr<DcmFileFormat>> load_object(const std::string& path, const ObjectKind& kind) {
  init_dcmtk();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Error{path + ": not found (or not a file)"};
  auto file = std::make_unique<DcmFileFormat>();
  const OFCondition st = file->loadFile(path.c_str());
  if (st.bad())
    return Error{path + ": not a readable DICOM file (" + std::string(st.text()) + "; truncated or damaged?)"};
  DcmDataset* ds = file->getDataset();
  const std::string modality = get_string(ds, DCM_Modality);
  const std::string sop_class = get_string(ds, DCM_SOPClassUID);
  if (sop_class != kind.sop_class_uid && !(sop_class.empty() && modality == kind.modality))
    return Error{path + ": is " + what_it_is(modality, sop_class) + ", not " + kind.name};
  return file;
}

}  // namespace rvx::dicom
