#include "io/dicom_series.h"

#include "io/dicom_attributes.h"
#include "scene/huge_pages.h"

#include <dcmtk/config/osconfig.h>  // must come first
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcpixel.h>
#include <dcmtk/dcmdata/dcxfer.h>

#include <algorithm>
#include <memory>
#include <cmath>
#include <functional>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <string_view>

#include "io/input_file.h"
#include "io/jpeg2000_frames.h"
#include "io/siemens_csa.h"
#include "scene/volume_bricks.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;

using dicom::get_double;
using dicom::get_doubles;
using dicom::get_int;
using dicom::get_string;
using dicom::has_bad_int;
using dicom::init_dcmtk;
using dicom::sequence_item;

std::string fmt(double v, int precision = 4) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

// First two bytes of a file without the 128-byte preamble are a group number; DICOM files
// without meta header (old ACR-NEMA style) start with group 0x0008 or 0x0002.
bool looks_like_dicom_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char buf[132] = {};
  in.read(buf, sizeof buf);
  const auto n = in.gcount();
  if (n >= 132 && std::memcmp(buf + 128, "DICM", 4) == 0) return true;
  if (n < 8) return false;
  const unsigned g_le = unsigned((unsigned char)buf[0]) | unsigned((unsigned char)buf[1]) << 8;
  const unsigned g_be = unsigned((unsigned char)buf[1]) | unsigned((unsigned char)buf[0]) << 8;
  return g_le == 0x0002 || g_le == 0x0008 || g_be == 0x0002 || g_be == 0x0008;
}

struct ParsedFile {
  std::string skip_reason;  // set: the file gives no slices
  std::string series_uid;   // known even for some bad files, so their series can be refused
  bool is_image = false;    // has Rows/Columns: a broken image counts against its series
  std::vector<DicomSlice> slices;
  std::vector<std::string> sop_uids;  // per slice: SOP instance + frame, to drop copies
  DicomStack proto;  // stack-level attributes of this file
};

bool integral(double v) { return std::abs(v - std::round(v)) < 1e-6; }

bool plausible_position(const double* p) {
  return std::abs(p[0]) <= 1e6 && std::abs(p[1]) <= 1e6 && std::abs(p[2]) <= 1e6;
}

// A Siemens mosaic: one stored image holding a grid of tiles, one tile per slice. The CSA
// header gives the slice count and the normal; the tile grid is the smallest square that holds
// them. ImagePositionPatient is the mosaic's corner, so the first tile's is shifted by half the
// difference of the sizes (dcm2niix, nibabel's dicom_mosaic). Empty on success, else the problem.
std::string cut_mosaic(DcmDataset* ds, DicomStack& s, const double* ipp,
                       const std::function<void(int, const double*)>& add) {
  int block = -1;
  for (Uint16 e = 0x10; e <= 0xff && block < 0; ++e)
    if (get_string(ds, DcmTagKey(0x0029, e)) == "SIEMENS CSA HEADER") block = e;
  DcmElement* csa = nullptr;
  Uint8* bytes = nullptr;
  if (block < 0 || ds->findAndGetElement(DcmTagKey(0x0029, Uint16(block << 8 | 0x10)), csa).bad() || !csa ||
      csa->getUint8Array(bytes).bad() || !bytes)
    return "has no Siemens CSA image header: cannot cut it into slices";
  auto tags = parse_siemens_csa(std::string_view(reinterpret_cast<const char*>(bytes), csa->getLength()));
  if (!tags) return "has an unreadable CSA header (" + tags.error() + ")";
  auto value = [&](const char* name) -> const std::vector<std::string>* {
    auto it = tags->find(name);
    return it == tags->end() || it->second.empty() ? nullptr : &it->second;
  };
  const auto* count_text = value("NumberOfImagesInMosaic");
  const auto* normal_text = value("SliceNormalVector");
  if (!count_text || !normal_text || normal_text->size() != 3)
    return std::string("lacks ") + (!count_text ? "NumberOfImagesInMosaic" : "SliceNormalVector") +
           " in its CSA header: cannot cut it into slices";
  char* end = nullptr;
  const long count = std::strtol(count_text->front().c_str(), &end, 10);
  if (*end != '\0' || count < 1 || count > 4096) return "has an invalid NumberOfImagesInMosaic '" + count_text->front() + "'";
  glm::dvec3 normal;
  for (int a = 0; a < 3; ++a) {
    normal[a] = std::strtod((*normal_text)[std::size_t(a)].c_str(), &end);
    if (*end != '\0' || !std::isfinite(normal[a])) return "has an invalid SliceNormalVector";
  }
  const glm::dvec3 cross = glm::cross(s.row_cosine, s.column_cosine);
  if (std::abs(glm::length(normal) - 1.0) > 1e-3 || std::abs(std::abs(glm::dot(normal, cross)) - 1.0) > 1e-3)
    return "has a SliceNormalVector that is not the normal of ImageOrientationPatient";
  const int grid = int(std::ceil(std::sqrt(double(count)) - 1e-9));
  if (s.columns % grid || s.rows % grid)
    return "of " + std::to_string(s.columns) + "x" + std::to_string(s.rows) + " does not split into " +
           std::to_string(grid) + "x" + std::to_string(grid) + " tiles";
  double spacing = 0.0;
  if (!get_double(ds, DCM_SpacingBetweenSlices, spacing) || !(spacing > 0.0)) spacing = s.slice_thickness_mm;
  if (!(spacing > 0.0) || spacing > 1e3) return "has neither SpacingBetweenSlices nor SliceThickness";
  s.mosaic_columns = s.columns;
  s.mosaic_rows = s.rows;
  s.columns /= grid;
  s.rows /= grid;
  const glm::dvec3 first = glm::dvec3(ipp[0], ipp[1], ipp[2]) +
                           s.row_cosine * (s.column_spacing_mm * 0.5 * double(s.mosaic_columns - s.columns)) +
                           s.column_cosine * (s.row_spacing_mm * 0.5 * double(s.mosaic_rows - s.rows));
  for (int k = 0; k < int(count); ++k) {
    const glm::dvec3 p = first + double(k) * spacing * normal;
    const double q[3] = {p.x, p.y, p.z};
    add(k, q);
  }
  return {};
}

ParsedFile parse_file(const std::string& path) {
  ParsedFile pf;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return pf.skip_reason = "cannot read file size", pf;
  if (size == 0) return pf.skip_reason = "file is empty", pf;
  if (!looks_like_dicom_bytes(path)) return pf.skip_reason = "not a DICOM file", pf;

  DcmFileFormat ff;
  // Values over 4 KiB (the pixel data) stay on disk until needed.
  const OFCondition st = ff.loadFile(path.c_str(), EXS_Unknown, EGL_noChange, 4096, ERM_autoDetect);
  DcmDataset* ds = ff.getDataset();
  pf.series_uid = get_string(ds, DCM_SeriesInstanceUID);
  pf.proto.modality = get_string(ds, DCM_Modality);
  pf.proto.description = get_string(ds, DCM_SeriesDescription);
  pf.proto.series_number = get_int(ds, DCM_SeriesNumber, 0);
  pf.is_image = get_int(ds, DCM_Rows, 0) > 0;
  if (st.bad()) {
    // A file that starts as DICOM but cannot be parsed to its end is cut off or corrupt.
    pf.skip_reason = std::string(pf.is_image ? "truncated or damaged DICOM (" : "unreadable DICOM (") + st.text() + ")";
    return pf;
  }
  if (pf.series_uid.empty() && get_string(ds, DCM_SOPClassUID).empty())
    return pf.skip_reason = "not a DICOM file", pf;
  DcmElement* pixel = nullptr;
  const bool has_pixels = ds->findAndGetElement(DCM_PixelData, pixel).good() && pixel;
  if (!pf.is_image && !has_pixels) return pf.skip_reason = "no image (no pixel data)", pf;
  if (!has_pixels) return pf.skip_reason = "missing pixel data", pf;
  if (pf.series_uid.empty()) return pf.skip_reason = "missing SeriesInstanceUID", pf;

  auto& s = pf.proto;
  s.series_uid = pf.series_uid;
  s.modality = get_string(ds, DCM_Modality);
  s.description = get_string(ds, DCM_SeriesDescription);
  s.series_number = get_int(ds, DCM_SeriesNumber, 0);
  s.frame_of_reference_uid = get_string(ds, DCM_FrameOfReferenceUID);
  s.patient_position = get_string(ds, DCM_PatientPosition);
  PatientStudy& study = s.patient_study;
  study.patient_name = get_string(ds, DCM_PatientName);
  study.patient_id = get_string(ds, DCM_PatientID);
  study.patient_birth_date = get_string(ds, DCM_PatientBirthDate);
  study.patient_sex = get_string(ds, DCM_PatientSex);
  study.study_instance_uid = get_string(ds, DCM_StudyInstanceUID);
  study.study_date = get_string(ds, DCM_StudyDate);
  study.study_time = get_string(ds, DCM_StudyTime);
  study.study_id = get_string(ds, DCM_StudyID);
  study.study_description = get_string(ds, DCM_StudyDescription);
  study.accession_number = get_string(ds, DCM_AccessionNumber);
  study.referring_physician = get_string(ds, DCM_ReferringPhysicianName);
  study.series_instance_uid = s.series_uid;
  study.series_description = s.description;
  study.frame_of_reference_uid = get_string(ds, DCM_FrameOfReferenceUID);
  study.sop_class_uid = get_string(ds, DCM_SOPClassUID);
  study.sop_instance_uid = get_string(ds, DCM_SOPInstanceUID);
  study.institution_name = get_string(ds, DCM_InstitutionName);
  study.manufacturer = get_string(ds, DCM_Manufacturer);
  const std::string image_type = get_string(ds, DCM_ImageType);
  s.localizer = image_type.find("LOCALIZER") != std::string::npos;
  s.rows = get_int(ds, DCM_Rows, 0);
  s.columns = get_int(ds, DCM_Columns, 0);
  s.bits_allocated = get_int(ds, DCM_BitsAllocated, 0);
  s.bits_stored = get_int(ds, DCM_BitsStored, s.bits_allocated);
  s.high_bit = get_int(ds, DCM_HighBit, s.bits_stored - 1);
  s.pixel_representation = get_int(ds, DCM_PixelRepresentation, 0);
  const int samples = get_int(ds, DCM_SamplesPerPixel, 1);
  const std::string photometric = get_string(ds, DCM_PhotometricInterpretation);
  for (const auto& key : {DCM_NumberOfFrames, DCM_Rows, DCM_Columns, DCM_BitsAllocated, DCM_BitsStored})
    if (has_bad_int(ds, key))
      return pf.skip_reason = std::string("invalid value '") + get_string(ds, key) + "' for " +
                              DcmTag(key).getTagName() + " (bad VR or value)",
             pf;
  const int frames = get_int(ds, DCM_NumberOfFrames, 1);
  if (frames < 1) return pf.skip_reason = "NumberOfFrames is " + std::to_string(frames), pf;

  if (s.rows <= 0 || s.columns <= 0) return pf.skip_reason = "missing or zero Rows/Columns", pf;
  // A frame over 1 GiB is no CT or MR slice; a tiny compressed file claiming one would have the
  // decoder allocate it first.
  if (std::uint64_t(s.rows) * std::uint64_t(s.columns) * std::uint64_t(std::max(s.bits_allocated, 8) / 8) > (1ull << 30))
    return pf.skip_reason = "implausible image size " + std::to_string(s.columns) + "x" + std::to_string(s.rows) +
                            " (over 1 GiB per frame)", pf;
  if (frames > 100000) return pf.skip_reason = "implausible NumberOfFrames " + std::to_string(frames), pf;
  if (samples != 1 || (!photometric.empty() && photometric.rfind("MONOCHROME", 0) != 0))
    return pf.skip_reason = "colour image (" + photometric + "), not a scalar volume slice", pf;
  if (s.bits_allocated != 8 && s.bits_allocated != 16 && s.bits_allocated != 32)
    return pf.skip_reason = "unsupported BitsAllocated " + std::to_string(s.bits_allocated), pf;
  if (s.bits_stored < 1 || s.bits_stored > s.bits_allocated || s.high_bit < s.bits_stored - 1 ||
      s.high_bit >= s.bits_allocated)
    return pf.skip_reason = "inconsistent BitsStored/HighBit", pf;

  const DcmXfer xfer(ds->getOriginalXfer());
  if (xfer.isEncapsulated()) {
    const auto x = xfer.getXfer();
    s.jpeg2000 = x == EXS_JPEG2000LosslessOnly || x == EXS_JPEG2000;
    const bool decodable = x == EXS_RLELossless || x == EXS_JPEGLSLossless || x == EXS_JPEGLSLossy || s.jpeg2000 ||
                           (x >= EXS_JPEGProcess1 && x <= EXS_JPEGProcess14SV1);
    if (!decodable)
      return pf.skip_reason = std::string("transfer syntax '") + xfer.getXferName() + "' cannot be decoded", pf;
  } else {
    const std::uint64_t need = std::uint64_t(s.rows) * s.columns * frames * (s.bits_allocated / 8);
    if (pixel->getLength() < need)
      return pf.skip_reason = "pixel data holds " + std::to_string(pixel->getLength()) + " bytes, " +
                              std::to_string(need) + " needed (truncated?)",
             pf;
    // Trailing padding is tolerated; a whole frame or more means the header's frames or sizes
    // do not describe the data.
    const std::uint64_t frame_bytes = need / std::uint64_t(frames);
    if (pixel->getLength() >= need + frame_bytes)
      return pf.skip_reason = "pixel data holds " + std::to_string(pixel->getLength()) + " bytes but Rows, Columns, " +
                              "BitsAllocated and NumberOfFrames describe " + std::to_string(need),
             pf;
  }

  // Geometry: top level for single-frame files; shared/per-frame functional groups for
  // enhanced multi-frame objects.
  DcmItem* shared = sequence_item(ds, DCM_SharedFunctionalGroupsSequence);
  auto find_in_groups = [&](DcmItem* frame_item, const DcmTagKey& seq) -> DcmItem* {
    if (DcmItem* it = sequence_item(frame_item, seq)) return it;
    return sequence_item(shared, seq);
  };
  double iop[6], ps[2];
  DcmItem* first_frame = sequence_item(ds, DCM_PerFrameFunctionalGroupsSequence, 0);
  bool have_iop = get_doubles(ds, DCM_ImageOrientationPatient, iop, 6) ||
                  get_doubles(find_in_groups(first_frame, DCM_PlaneOrientationSequence),
                              DCM_ImageOrientationPatient, iop, 6);
  bool have_ps = get_doubles(ds, DCM_PixelSpacing, ps, 2) ||
                 get_doubles(find_in_groups(first_frame, DCM_PixelMeasuresSequence), DCM_PixelSpacing, ps, 2);
  double thickness = 0.0;
  if (!get_double(ds, DCM_SliceThickness, thickness))
    get_double(find_in_groups(first_frame, DCM_PixelMeasuresSequence), DCM_SliceThickness, thickness);
  if (!have_iop) return pf.skip_reason = "missing or invalid ImageOrientationPatient (cannot place it in patient space)", pf;
  if (!have_ps) return pf.skip_reason = "missing or invalid PixelSpacing (cannot place it in patient space)", pf;
  if (!(ps[0] > 0.0) || !(ps[1] > 0.0)) return pf.skip_reason = "PixelSpacing is not positive", pf;
  // Real pixels lie between a micrometre and a metre; anything else is a corrupt value that
  // would render as a blank image.
  if (ps[0] < 1e-3 || ps[1] < 1e-3 || ps[0] > 1e3 || ps[1] > 1e3)
    return pf.skip_reason = "implausible PixelSpacing " + fmt(ps[0]) + "\\" + fmt(ps[1]) + " mm", pf;
  s.row_cosine = {iop[0], iop[1], iop[2]};
  s.column_cosine = {iop[3], iop[4], iop[5]};
  s.row_spacing_mm = ps[0];
  s.column_spacing_mm = ps[1];
  s.slice_thickness_mm = thickness;
  get_double(ds, DCM_GantryDetectorTilt, s.gantry_tilt_tag_deg);

  double slope = 1.0, intercept = 0.0;
  // Present but unreadable ("abc", NaN) is not 1: the values would be wrong.
  for (const auto& key : {DCM_RescaleSlope, DCM_RescaleIntercept, DCM_DoseGridScaling})
    if (ds->tagExistsWithValue(key)) {
      double v = 0.0;
      if (!get_double(ds, key, v))
        return pf.skip_reason = std::string("unreadable ") + DcmTag(key).getTagName() + " '" + get_string(ds, key) + "'", pf;
    }
  get_double(ds, DCM_RescaleSlope, slope);
  get_double(ds, DCM_RescaleIntercept, intercept);
  if (s.modality == "RTDOSE") get_double(ds, DCM_DoseGridScaling, slope);
  if (slope == 0.0) return pf.skip_reason = "RescaleSlope is 0 (every voxel would be the intercept)", pf;
  const std::string sop = get_string(ds, DCM_SOPInstanceUID);
  const int instance = get_int(ds, DCM_InstanceNumber, 0);

  auto add_slice = [&](int frame, const double* ipp, double sl, double in, int tile = -1) {
    DicomSlice sl_;
    sl_.file = path;
    sl_.frame = frame;
    sl_.tile = tile;
    sl_.position_mm = {ipp[0], ipp[1], ipp[2]};
    sl_.slope = sl;
    sl_.intercept = in;
    sl_.instance_number = instance;
    pf.slices.push_back(sl_);
    const std::string id = "#" + std::to_string(frame) + (tile >= 0 ? "." + std::to_string(tile) : "");
    pf.sop_uids.push_back((sop.empty() ? path : sop) + id);
  };

  double ipp[3];
  if (frames == 1) {
    if (!get_doubles(ds, DCM_ImagePositionPatient, ipp, 3) &&
        !get_doubles(find_in_groups(first_frame, DCM_PlanePositionSequence), DCM_ImagePositionPatient, ipp, 3))
      return pf.skip_reason = "missing or invalid ImagePositionPatient (cannot place it in patient space)", pf;
    if (!plausible_position(ipp)) return pf.skip_reason = "implausible ImagePositionPatient (beyond 1 km)", pf;
    if (image_type.find("MOSAIC") != std::string::npos) {
      if (auto why = cut_mosaic(ds, s, ipp, [&](int tile, const double* p) { add_slice(0, p, slope, intercept, tile); });
          !why.empty())
        return pf.skip_reason = "Siemens mosaic (ImageType MOSAIC) " + why, pf;
      return pf;
    }
    add_slice(0, ipp, slope, intercept);
    return pf;
  }
  // Multi-frame: every frame needs its own position.
  if (first_frame) {
    for (int f = 0; f < frames; ++f) {
      DcmItem* fi = sequence_item(ds, DCM_PerFrameFunctionalGroupsSequence, f);
      if (!fi || !get_doubles(find_in_groups(fi, DCM_PlanePositionSequence), DCM_ImagePositionPatient, ipp, 3))
        return pf.skip_reason = "multi-frame file: frame " + std::to_string(f + 1) + " has no position", pf;
      if (!plausible_position(ipp)) return pf.skip_reason = "implausible ImagePositionPatient (beyond 1 km)", pf;
      double fiop[6];
      if (get_doubles(find_in_groups(fi, DCM_PlaneOrientationSequence), DCM_ImageOrientationPatient, fiop, 6))
        for (int a = 0; a < 6; ++a)
          if (std::abs(fiop[a] - iop[a]) > 1e-4)
            return pf.skip_reason = "multi-frame file: frames differ in orientation", pf;
      double fsl = slope, fin = intercept;
      DcmItem* pvt = find_in_groups(fi, DCM_PixelValueTransformationSequence);
      get_double(pvt, DCM_RescaleSlope, fsl);
      get_double(pvt, DCM_RescaleIntercept, fin);
      add_slice(f, ipp, fsl, fin);
    }
    return pf;
  }
  if (get_doubles(ds, DCM_ImagePositionPatient, ipp, 3)) {
    // RT dose style: offsets along the normal from the first frame's position.
    const glm::dvec3 n = glm::normalize(glm::cross(s.row_cosine, s.column_cosine));
    std::vector<double> offsets(frames);
    bool have_offsets = true;
    for (int f = 0; f < frames && have_offsets; ++f)
      have_offsets = ds->findAndGetFloat64(DCM_GridFrameOffsetVector, offsets[f], f).good() && std::isfinite(offsets[f]);
    if (have_offsets) {
      for (int f = 0; f < frames; ++f) {
        const double p[3] = {ipp[0] + offsets[f] * n.x, ipp[1] + offsets[f] * n.y, ipp[2] + offsets[f] * n.z};
        if (!plausible_position(p)) return pf.skip_reason = "implausible ImagePositionPatient or GridFrameOffsetVector", pf;
        add_slice(f, p, slope, intercept);
      }
      return pf;
    }
  }
  pf.skip_reason = "multi-frame file without per-frame positions (cine or capture), not a volume";
  return pf;
}

// Decodes the stack's frames one at a time, keeping one dataset open (files are visited in slice
// order); JPEG 2000 files are decoded whole by GDCM once. A mosaic's frame is the whole mosaic.
class FrameReader {
 public:
  explicit FrameReader(const DicomStack& s)
      : s_(s),
        stored_rows_(s.mosaic_rows ? s.mosaic_rows : s.rows),
        stored_columns_(s.mosaic_columns ? s.mosaic_columns : s.columns),
        frame_bytes_(std::size_t(stored_rows_) * std::size_t(stored_columns_) * std::size_t(s.bits_allocated / 8)) {}

  // The stored bytes of `frame` of `file`, or the problem (naming the file).
  Result<const std::vector<unsigned char>*> frame(const std::string& file, int frame) {
    if (file == cached_file_ && frame == cached_frame_) return &buffer_;
    if (file != open_path_) {
      ff_ = std::make_unique<DcmFileFormat>();
      const OFCondition st = ff_->loadFile(file.c_str(), EXS_Unknown, EGL_noChange, 4096, ERM_autoDetect);
      if (st.bad()) return Error{file + ": unreadable DICOM (" + std::string(st.text()) + ")"};
      open_path_ = file;
      start_fragment_ = 0;
      last_frame_ = -1;
      j2k_.clear();
    }
    cached_file_.clear();
    buffer_.resize(frame_bytes_);
    DcmDataset* ds = ff_->getDataset();
    if (s_.jpeg2000) {
      if (j2k_.empty()) {
        const int frames = std::max(get_int(ds, DCM_NumberOfFrames, 1), 1);
        auto all = decode_jpeg2000_frames(file, frame_bytes_ * std::size_t(frames));
        if (!all) return Error{file + ": " + all.error()};
        j2k_ = std::move(*all);
      }
      if (std::size_t(frame + 1) * frame_bytes_ > j2k_.size()) return Error{file + ": frame " + std::to_string(frame + 1) + " is missing"};
      std::memcpy(buffer_.data(), j2k_.data() + std::size_t(frame) * frame_bytes_, frame_bytes_);
    } else {
      DcmElement* pixel = nullptr;
      if (ds->findAndGetElement(DCM_PixelData, pixel).bad() || !pixel) return Error{file + ": missing pixel data"};
      // The fragment hint is only valid for the next frame; otherwise DCMTK finds the fragment.
      if (frame != last_frame_ + 1) start_fragment_ = 0;
      OFString colour_model;
      const OFCondition fst = pixel->getUncompressedFrame(ds, Uint32(frame), start_fragment_, buffer_.data(),
                                                          Uint32(buffer_.size()), colour_model, nullptr);
      if (fst.bad())
        return Error{file + ": cannot decode frame " + std::to_string(frame + 1) + " (" + std::string(fst.text()) + ")"};
      last_frame_ = frame;
    }
    cached_file_ = file;
    cached_frame_ = frame;
    return &buffer_;
  }

  // The slice's own rows x columns bytes (its tile of a mosaic).
  Result<std::vector<unsigned char>> slice_bytes(const DicomSlice& sl) {
    auto f = frame(sl.file, sl.frame);
    if (!f) return Error{f.error()};
    if (sl.tile < 0) return **f;
    const std::size_t bytes = std::size_t(s_.bits_allocated / 8);
    const int grid = s_.mosaic_columns / s_.columns;
    const std::size_t x0 = std::size_t(sl.tile % grid) * std::size_t(s_.columns);
    const std::size_t y0 = std::size_t(sl.tile / grid) * std::size_t(s_.rows);
    std::vector<unsigned char> out(std::size_t(s_.rows) * std::size_t(s_.columns) * bytes);
    for (int j = 0; j < s_.rows; ++j)
      std::memcpy(out.data() + std::size_t(j) * std::size_t(s_.columns) * bytes,
                  (*f)->data() + ((y0 + std::size_t(j)) * std::size_t(stored_columns_) + x0) * bytes,
                  std::size_t(s_.columns) * bytes);
    return out;
  }

 private:
  const DicomStack& s_;
  int stored_rows_, stored_columns_;
  std::size_t frame_bytes_;
  std::string open_path_;
  std::unique_ptr<DcmFileFormat> ff_;
  Uint32 start_fragment_ = 0;
  int last_frame_ = -1;
  std::vector<char> j2k_;
  std::vector<unsigned char> buffer_;
  std::string cached_file_;
  int cached_frame_ = -1;
};

bool same_file_bytes(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::file_size(a, ec) != fs::file_size(b, ec)) return false;
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  std::vector<char> ba(1 << 16), bb(1 << 16);
  while (fa && fb) {
    fa.read(ba.data(), std::streamsize(ba.size()));
    fb.read(bb.data(), std::streamsize(bb.size()));
    if (fa.gcount() != fb.gcount() || std::memcmp(ba.data(), bb.data(), std::size_t(fa.gcount())) != 0) return false;
  }
  return true;
}

// Two slices that claim the same SOP instance: copies when their pixels agree (the files may
// differ in other attributes); an unreadable one counts as different.
bool same_pixels(const DicomStack& s, const DicomSlice& a, const DicomSlice& b) {
  if (a.file == b.file || same_file_bytes(a.file, b.file)) return true;
  FrameReader ra(s), rb(s);
  auto pa = ra.slice_bytes(a);
  auto pb = rb.slice_bytes(b);
  return pa.ok() && pb.ok() && *pa == *pb;
}

// Whether two images can share one voxel grid: same series, size, pixel format and (within
// DS rounding) orientation and pixel spacing. A tolerance, not a rounded key, so values that
// straddle a rounding boundary stay together.
bool same_stack(const DicomStack& a, const DicomStack& b) {
  if (a.series_uid != b.series_uid || a.localizer != b.localizer || a.rows != b.rows || a.columns != b.columns ||
      a.bits_allocated != b.bits_allocated || a.pixel_representation != b.pixel_representation)
    return false;
  for (int c = 0; c < 3; ++c)
    if (std::abs(a.row_cosine[c] - b.row_cosine[c]) > 1e-4 || std::abs(a.column_cosine[c] - b.column_cosine[c]) > 1e-4)
      return false;
  auto near = [](double x, double y) { return std::abs(x - y) <= 1e-4 * std::max(1.0, std::abs(x)); };
  return near(a.row_spacing_mm, b.row_spacing_mm) && near(a.column_spacing_mm, b.column_spacing_mm);
}

// Sorts the slices and derives the voxel grid, or says why there is none.
void check_stack(DicomStack& s, const std::vector<std::string>& sop_uids, const DicomOptions& options) {
  if (s.localizer) {
    s.problem = "localizer/scout images, not a volume";
    return;
  }
  glm::dvec3 row = s.row_cosine, col = s.column_cosine;
  if (std::abs(glm::length(row) - 1.0) > 1e-3 || std::abs(glm::length(col) - 1.0) > 1e-3 ||
      std::abs(glm::dot(row, col)) > 1e-3) {
    s.problem = "ImageOrientationPatient is not two orthonormal vectors";
    return;
  }
  row = glm::normalize(row);
  col = glm::normalize(col - glm::dot(col, row) * row);
  const glm::dvec3 n = glm::cross(row, col);

  // Identical copies of a SOP instance (the same file twice) are harmless: keep one. Copies
  // that disagree on the position are not copies.
  {
    std::map<std::string, std::size_t> seen;  // uid -> index in kept
    std::vector<DicomSlice> kept;
    std::size_t dropped = 0;
    for (std::size_t i = 0; i < s.slices.size(); ++i) {
      auto [it, fresh] = seen.try_emplace(sop_uids[i], kept.size());
      if (fresh) {
        kept.push_back(s.slices[i]);
        continue;
      }
      if (glm::length(kept[it->second].position_mm - s.slices[i].position_mm) > 0.01) {
        s.problem = "two files claim the same image (SOP instance " + sop_uids[i] + ") at different positions: " +
                    kept[it->second].file + ", " + s.slices[i].file;
        return;
      }
      if (!same_pixels(s, kept[it->second], s.slices[i])) {
        s.problem = "two files claim the same image (SOP instance " + sop_uids[i] + ") with different pixel data: " +
                    kept[it->second].file + ", " + s.slices[i].file;
        return;
      }
      ++dropped;
    }
    if (dropped) s.notes.push_back(std::to_string(dropped) + " duplicate copies of the same images ignored");
    s.slices = std::move(kept);
  }
  auto along = [&](const DicomSlice& sl) { return glm::dot(sl.position_mm, n); };
  std::stable_sort(s.slices.begin(), s.slices.end(),
                   [&](const DicomSlice& a, const DicomSlice& b) { return along(a) < along(b); });
  const std::size_t count = s.slices.size();
  std::size_t out_count = count;  // slices of the output grid (more when resampled)
  auto& g = s.geometry;
  g.dims = {s.columns, s.rows, int(count)};
  g.direction = glm::dmat3(row, col, n);
  g.origin_mm = s.slices.front().position_mm;
  double dz = s.slice_thickness_mm > 0.0 ? s.slice_thickness_mm : 1.0;
  if (count == 1) {
    s.notes.push_back("single image: slice thickness " + fmt(dz) + " mm used as spacing");
  } else {
    std::vector<double> gaps(count - 1);
    for (std::size_t k = 0; k + 1 < count; ++k) gaps[k] = along(s.slices[k + 1]) - along(s.slices[k]);
    for (std::size_t k = 0; k < gaps.size(); ++k)
      if (gaps[k] < 0.01) {
        std::size_t same = 2;
        while (k + same - 1 < gaps.size() && gaps[k + same - 1] < 0.01) ++same;
        s.problem = "duplicate slice positions: " + std::to_string(same) + " images at " + fmt(along(s.slices[k]), 6) +
                    " mm along the normal (" + fs::path(s.slices[k].file).filename().string() + ", " +
                    fs::path(s.slices[k + 1].file).filename().string() +
                    "); several echoes, phases or acquisitions in one series?";
        return;
      }
    std::vector<double> sorted = gaps;
    std::sort(sorted.begin(), sorted.end());
    const double m = sorted[sorted.size() / 2];
    const double gmin = sorted.front(), gmax = sorted.back();
    // Regular when every position lies within a tenth of a slice of the grid through the first
    // and last: positions written with few decimals still count, and error cannot accumulate.
    auto close = [](double g, double ref) { return std::abs(g - ref) <= 0.1 * ref + 0.001; };
    dz = (along(s.slices.back()) - along(s.slices.front())) / double(count - 1);
    double drift = 0.0;
    for (std::size_t k = 0; k < count; ++k)
      drift = std::max(drift, std::abs(along(s.slices[k]) - along(s.slices[0]) - double(k) * dz));
    if (drift > 0.1 * dz + 0.001) {
      // Gaps that are whole multiples of the smallest one: slices are missing. Anything else:
      // the spacing really varies.
      std::size_t missing = 0;
      std::string first_missing;
      bool multiples = true;
      for (std::size_t k = 0; k < gaps.size() && multiples; ++k) {
        const double n = std::round(gaps[k] / gmin);
        multiples = n >= 1.0 && close(gaps[k], n * gmin);
        if (multiples && n >= 2.0) {
          missing += std::size_t(n) - 1;
          if (first_missing.empty())
            first_missing = "between " + fmt(along(s.slices[k]), 6) + " and " + fmt(along(s.slices[k + 1]), 6) + " mm";
        }
      }
      if (multiples && missing) {
        s.problem = "missing slices: " + std::to_string(missing) + " slice(s) missing (first gap " + first_missing +
                    ", spacing " + fmt(gmin) + " mm)";
        return;
      }
      std::string example;
      for (std::size_t k = 0; k < gaps.size() && example.empty(); ++k)
        if (!close(gaps[k], m))
          example = ", e.g. " + fmt(gaps[k]) + " mm between " + fmt(along(s.slices[k]), 6) + " and " +
                    fmt(along(s.slices[k + 1]), 6) + " mm";
      const std::string range = "gaps from " + fmt(gmin) + " to " + fmt(gmax) + " mm (usual " + fmt(m) + " mm" + example;
      if (options.strict_spacing) {
        s.problem = "non-uniform slice spacing: " + range + "; positions drift up to " + fmt(drift) +
                    " mm from a regular grid)";
        return;
      }
      // Resampled along the normal at (at most) the smallest gap, so no part of the stack loses detail;
      // a few very close slices must not blow the grid up, hence at most 4x the slice count.
      const double span = along(s.slices.back()) - along(s.slices.front());
      const double target = std::max(gmin, span / (4.0 * double(count - 1)));
      out_count = std::size_t(std::ceil(span / target - 1e-6)) + 1;
      dz = span / double(out_count - 1);
      s.resampled = true;
      s.slice_z_mm.resize(count);
      for (std::size_t k = 0; k < count; ++k) s.slice_z_mm[k] = along(s.slices[k]) - along(s.slices[0]);
      s.notes.push_back("variable slice spacing (" + range + "): resampled linearly along the normal onto " +
                        std::to_string(out_count) + " slices of " + fmt(dz) + " mm");
    }
    const double tol = 0.01 * m + 0.001;
    if (drift > 0.01 && !s.resampled)
      s.notes.push_back("slice positions deviate up to " + fmt(drift) + " mm from the regular grid");
    if (s.slice_thickness_mm > 0.0 && std::abs(s.slice_thickness_mm - dz) > tol && !s.resampled)
      s.notes.push_back("slice spacing " + fmt(dz) + " mm from positions (SliceThickness says " +
                        fmt(s.slice_thickness_mm) + " mm)");

    // In-plane drift of the positions: zero for a plain stack, linear in k for a tilted gantry.
    const glm::dvec3 p0 = s.slices.front().position_mm;
    auto inplane = [&](std::size_t k) {
      const glm::dvec3 d = s.slices[k].position_mm - p0;
      return d - glm::dot(d, n) * n;
    };
    double max_off = 0.0;
    for (std::size_t k = 0; k < count; ++k) max_off = std::max(max_off, glm::length(inplane(k)));
    const double px = std::min(s.row_spacing_mm, s.column_spacing_mm);
    if (max_off > 0.05 * px) {
      const double span = along(s.slices.back()) - along(s.slices.front());
      const glm::dvec3 slope = inplane(count - 1) / span;
      double residual = 0.0;
      for (std::size_t k = 0; k < count; ++k)
        residual = std::max(residual, glm::length(inplane(k) - (along(s.slices[k]) - along(s.slices[0])) * slope));
      if (residual > 0.05 * px + 0.001) {
        s.problem = "slice positions do not lie on a straight line (in-plane offsets up to " + fmt(max_off) +
                    " mm that are not a constant tilt); several stacks in one series?";
        return;
      }
      s.tilt_deg = std::atan(glm::length(slope)) * 180.0 / M_PI;
      // Scanners tilt their gantry by at most about 30 deg; a larger drift is not a tilt.
      if (s.tilt_deg > 45.0) {
        s.problem = "slice positions shift " + fmt(glm::length(inplane(count - 1)) / double(count - 1)) +
                    " mm in-plane per slice (as a gantry tilt of " + fmt(s.tilt_deg) +
                    " deg, beyond any scanner's 30 deg); several stacks in one series?";
        return;
      }
      const double sa = glm::dot(slope, row) * dz / s.column_spacing_mm;  // columns per slice
      const double sb = glm::dot(slope, col) * dz / s.row_spacing_mm;     // rows per slice
      s.tilt_shift_px_per_slice = {sa, sb};
      s.tilt_shift_px_per_mm = {glm::dot(slope, row) / s.column_spacing_mm, glm::dot(slope, col) / s.row_spacing_mm};
      const double last = double(out_count - 1);
      const double amin = std::min(0.0, last * sa), amax = std::max(0.0, last * sa);
      const double bmin = std::min(0.0, last * sb), bmax = std::max(0.0, last * sb);
      s.tilt_origin_px = {-amin, -bmin};
      g.dims.x = s.columns + int(std::ceil(amax - amin - 1e-6));
      g.dims.y = s.rows + int(std::ceil(bmax - bmin - 1e-6));
      g.origin_mm = p0 + amin * s.column_spacing_mm * row + bmin * s.row_spacing_mm * col;
      s.notes.push_back("gantry tilt " + fmt(s.tilt_deg) + " deg: slices shifted in-plane onto a " +
                        std::to_string(g.dims.x) + "x" + std::to_string(g.dims.y) +
                        " grid along the slice normal (bilinear)");
    } else if (std::abs(s.gantry_tilt_tag_deg) > 0.01) {
      s.notes.push_back("GantryDetectorTilt says " + fmt(s.gantry_tilt_tag_deg) +
                        " deg but the positions lie along the normal: no correction needed");
    }
  }
  g.dims.z = int(out_count);
  g.spacing_mm = {s.column_spacing_mm, s.row_spacing_mm, dz};
  if (auto why = g.validate(); !why.empty()) s.problem = why;
}

// Raw stored value of pixel `i` of a frame buffer, masked and sign-extended.
struct PixelDecoder {
  int bytes, bits_stored, shift;
  bool is_signed;
  std::uint32_t mask;
  explicit PixelDecoder(const DicomStack& s)
      : bytes(s.bits_allocated / 8),
        bits_stored(s.bits_stored),
        shift(s.high_bit + 1 - s.bits_stored),
        is_signed(s.pixel_representation == 1),
        mask(s.bits_stored >= 32 ? 0xffffffffu : ((1u << s.bits_stored) - 1u)) {}
  double operator()(const unsigned char* buf, std::size_t i) const {
    std::uint32_t raw;
    if (bytes == 1) raw = buf[i];
    else if (bytes == 2) {
      std::uint16_t v;
      std::memcpy(&v, buf + 2 * i, 2);
      raw = v;
    } else std::memcpy(&raw, buf + 4 * i, 4);
    raw = (raw >> shift) & mask;
    if (is_signed && bits_stored < 32 && (raw >> (bits_stored - 1)) & 1u) return double(std::int64_t(raw) - (std::int64_t(1) << bits_stored));
    if (is_signed && bits_stored == 32) return double(std::int32_t(raw));
    return double(raw);
  }
  double min_raw() const { return is_signed ? -std::ldexp(1.0, bits_stored - 1) : 0.0; }
  double max_raw() const { return is_signed ? std::ldexp(1.0, bits_stored - 1) - 1.0 : std::ldexp(1.0, bits_stored) - 1.0; }
};

enum class OutType { u8, i16, u16, f32 };

// The narrowest type the values can need. `checked` means the type fits the values seen in
// practice but not every value the header allows, so each value is checked while loading.
OutType choose_type(const DicomStack& s, bool& checked) {
  checked = false;
  bool all_integral = true;
  const PixelDecoder dec(s);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& sl : s.slices) {
    all_integral = all_integral && integral(sl.slope) && integral(sl.intercept);
    for (double raw : {dec.min_raw(), dec.max_raw()}) {
      const double v = raw * sl.slope + sl.intercept;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!all_integral) return OutType::f32;
  if (s.bits_allocated == 8 && lo >= 0 && hi <= 255) return OutType::u8;
  if (lo >= -32768 && hi <= 32767) return OutType::i16;
  if (lo >= 0 && hi <= 65535) return OutType::u16;
  // E.g. signed 16-bit CT with intercept -1024: real data fits int16, the header's range not.
  if (s.bits_allocated <= 16) {
    checked = true;
    return lo < 0 ? OutType::i16 : OutType::u16;
  }
  return OutType::f32;
}

struct Overflow {};

template <class T>
Result<Volume> load_as(const DicomStack& s, bool checked, const LoadControl* control) {
  const auto& g = s.geometry;
  Volume vol;
  vol.geometry = g;
  vol.modality = s.modality;
  vol.frame_of_reference_uid = s.frame_of_reference_uid;
  vol.patient_position = s.patient_position;
  vol.patient_study = s.patient_study;
  const std::size_t plane_in = std::size_t(s.rows) * std::size_t(s.columns);
  const std::size_t stored = std::size_t(s.mosaic_rows ? s.mosaic_rows : s.rows) *
                             std::size_t(s.mosaic_columns ? s.mosaic_columns : s.columns) * std::size_t(s.bits_allocated / 8);
  // The peak: the voxels, two decoded planes and one stored frame.
  if (auto why = check_memory(std::uint64_t(g.voxel_count()) * sizeof(T) + 2 * plane_in * sizeof(double) + 2 * stored,
                              "the voxels");
      !why.empty())
    return Error{s.slices.front().file + ": " + why};
  // The first slice is decoded before the volume is allocated: a corrupt compressed file fails
  // here without the whole volume's memory.
  FrameReader reader(s);
  if (auto first = reader.slice_bytes(s.slices.front()); !first) return Error{first.error()};
  std::vector<T> voxels;
  try {
    reserve_advised(voxels, g.voxel_count());  // huge pages where offered (scene/huge_pages.h)
    voxels.assign(g.voxel_count(), T{});
  } catch (const std::bad_alloc&) {
    return Error{s.slices.front().file + ": not enough memory for a " + std::to_string(g.dims.x) + "x" +
                 std::to_string(g.dims.y) + "x" + std::to_string(g.dims.z) + " volume"};
  }
  const PixelDecoder dec(s);
  const std::size_t plane_out = std::size_t(g.dims.x) * std::size_t(g.dims.y);
  // The bricks' ranges slab by slab as the slices are written (still in cache): the renderer's
  // first frame need not stream the voxels again (scene/volume_bricks.h).
  VolumeBricksBuilder<T> bricks(g.dims);
  const bool tilted = s.tilt_deg != 0.0;
  const double fill = s.modality == "CT" ? -1024.0 : 0.0;

  auto store = [&](double v) -> T {
    if constexpr (std::is_integral_v<T>) {
      const double r = std::round(v);
      if (checked && (r < double(std::numeric_limits<T>::min()) || r > double(std::numeric_limits<T>::max())))
        throw Overflow{};
      return T(r);
    } else {
      return T(v);
    }
  };

  // Input slices decoded into rescaled planes; two are kept for the interpolation between them.
  struct Plane {
    std::size_t index = std::size_t(-1);
    std::vector<double> values;
  };
  Plane planes[2];
  auto decode_into = [&](Plane& p, std::size_t index) -> std::string {
    const DicomSlice& sl = s.slices[index];
    auto bytes = reader.slice_bytes(sl);
    if (!bytes) return bytes.error();
    p.values.resize(plane_in);
    for (std::size_t i = 0; i < plane_in; ++i) p.values[i] = dec(bytes->data(), i) * sl.slope + sl.intercept;
    p.index = index;
    return {};
  };
  auto get_plane = [&](std::size_t index) -> Result<const Plane*> {
    for (auto& p : planes)
      if (p.index == index) return &p;
    // Replace the plane with the smaller index: the walk only moves forward.
    Plane& victim = planes[0].index == std::size_t(-1) ? planes[0]
                    : planes[1].index == std::size_t(-1) ? planes[1]
                    : (planes[0].index < planes[1].index ? planes[0] : planes[1]);
    if (auto why = decode_into(victim, index); !why.empty()) return Error{why};
    return &victim;
  };
  // Bilinear sample of an input plane whose first pixel sits at (ox, oy) of the output grid.
  auto sample = [&](const std::vector<double>& values, double ox, double oy, int i, int j) {
    const double x = double(i) - ox, y = double(j) - oy;
    if (!(x >= -1e-9 && y >= -1e-9 && x <= s.columns - 1 + 1e-9 && y <= s.rows - 1 + 1e-9)) return fill;
    const int x0 = std::min(int(std::floor(x)), s.columns - 1), y0 = std::min(int(std::floor(y)), s.rows - 1);
    const int x1 = std::min(x0 + 1, s.columns - 1), y1 = std::min(y0 + 1, s.rows - 1);
    const double fx = std::clamp(x - x0, 0.0, 1.0), fy = std::clamp(y - y0, 0.0, 1.0);
    auto at = [&](int xi, int yi) { return values[std::size_t(yi) * std::size_t(s.columns) + std::size_t(xi)]; };
    return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
  };

  std::size_t a = 0;  // resampled: the input slice at or below the output slice
  for (int k = 0; k < g.dims.z; ++k) {
    if (control && control->cancelled()) return Error{s.slices[std::min<std::size_t>(a, s.slices.size() - 1)].file + ": loading cancelled"};
    T* out = voxels.data() + std::size_t(k) * plane_out;
    if (!s.resampled) {
      auto p = get_plane(std::size_t(k));
      if (!p) return Error{p.error()};
      const std::vector<double>& values = (*p)->values;
      if (!tilted) {
        for (std::size_t i = 0; i < plane_in; ++i) out[i] = store(values[i]);
      } else {
        // Output (i', j') in slice k comes from source (i' - ox - k*sa, j' - oy - k*sb).
        const double ox = s.tilt_origin_px.x + double(k) * s.tilt_shift_px_per_slice.x;
        const double oy = s.tilt_origin_px.y + double(k) * s.tilt_shift_px_per_slice.y;
        for (int j = 0; j < g.dims.y; ++j)
          for (int i = 0; i < g.dims.x; ++i) out[std::size_t(j) * std::size_t(g.dims.x) + std::size_t(i)] = store(sample(values, ox, oy, i, j));
      }
    } else {
      const double z = double(k) * g.spacing_mm.z;
      while (a + 2 < s.slices.size() && s.slice_z_mm[a + 1] <= z) ++a;
      const double za = s.slice_z_mm[a], zb = s.slice_z_mm[a + 1];
      const double t = std::clamp((z - za) / (zb - za), 0.0, 1.0);
      auto pa = get_plane(a);
      if (!pa) return Error{pa.error()};
      auto pb = get_plane(a + 1);
      if (!pb) return Error{pb.error()};
      const std::vector<double>& va = (*pa)->values;
      const std::vector<double>& vb = (*pb)->values;
      const double oxa = s.tilt_origin_px.x + za * s.tilt_shift_px_per_mm.x, oya = s.tilt_origin_px.y + za * s.tilt_shift_px_per_mm.y;
      const double oxb = s.tilt_origin_px.x + zb * s.tilt_shift_px_per_mm.x, oyb = s.tilt_origin_px.y + zb * s.tilt_shift_px_per_mm.y;
      for (int j = 0; j < g.dims.y; ++j)
        for (int i = 0; i < g.dims.x; ++i) {
          const double v = tilted ? (1 - t) * sample(va, oxa, oya, i, j) + t * sample(vb, oxb, oyb, i, j)
                                  : (1 - t) * va[std::size_t(j) * std::size_t(s.columns) + std::size_t(i)] +
                                        t * vb[std::size_t(j) * std::size_t(s.columns) + std::size_t(i)];
          out[std::size_t(j) * std::size_t(g.dims.x) + std::size_t(i)] = store(v);
        }
    }
    bricks.read_up_to(voxels.data(), std::size_t(k + 1) * plane_out);
    if (control) control->report(double(k + 1) / double(g.dims.z), "reading slices");
  }
  auto ranges = std::make_shared<const VolumeBricks>(bricks.finish(voxels));
  vol.voxels = std::move(voxels);  // the buffer the bricks name
  vol.bricks = std::move(ranges);
  return vol;
}

}  // namespace

bool is_dicom_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) == 0) return false;
  if (!looks_like_dicom_bytes(path)) return false;
  init_dcmtk();
  DcmFileFormat ff;
  return ff.loadFileUntilTag(path.c_str(), EXS_Unknown, EGL_noChange, 4096, ERM_autoDetect, DCM_PixelData).good();
}

std::string dicom_modality(const std::string& path) {
  if (!is_dicom_file(path)) return {};
  DcmFileFormat ff;
  if (ff.loadFileUntilTag(path.c_str(), EXS_Unknown, EGL_noChange, 4096, ERM_autoDetect, DCM_PixelData).bad()) return {};
  return get_string(ff.getDataset(), DCM_Modality);
}

Result<DicomScan> scan_dicom(const std::string& path, const LoadControl* control, const DicomOptions& options) {
  init_dcmtk();
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path + ": not found"};
  DicomScan scan;
  scan.root = path;
  std::vector<std::string> files;
  if (fs::is_directory(path, ec)) {
    for (fs::recursive_directory_iterator it(path, fs::directory_options::skip_permission_denied, ec), end;
         !ec && it != end; it.increment(ec))
      if (it->is_regular_file(ec)) files.push_back(it->path().string());
    if (ec) return Error{path + ": cannot list folder (" + ec.message() + ")"};
    std::sort(files.begin(), files.end());
  } else {
    // A pipe or device would block the read; an empty file is named as such.
    if (auto why = check_input_file(path, "DICOM"); !why.empty()) return Error{why};
    files.push_back(path);
  }

  std::map<std::string, DicomStack> stacks;  // by stack key
  std::map<std::string, std::vector<std::string>> sops;
  std::map<std::string, std::vector<std::string>> lost;  // series uid -> unreadable files
  std::map<std::string, DicomStack> lost_proto;
  std::map<std::string, std::vector<std::string>> keys_of_series;
  for (std::size_t f = 0; f < files.size(); ++f) {
    if (control && control->cancelled()) return Error{path + ": scan cancelled"};
    ParsedFile pf = parse_file(files[f]);
    if (!pf.skip_reason.empty()) {
      scan.skipped.push_back({files[f], pf.skip_reason});
      if (pf.is_image && !pf.series_uid.empty()) {
        lost[pf.series_uid].push_back(files[f] + ": " + pf.skip_reason);
        lost_proto.try_emplace(pf.series_uid, pf.proto);
      }
    } else {
      auto& candidates = keys_of_series[pf.series_uid];
      std::string key;
      for (const auto& k : candidates)
        if (same_stack(stacks.at(k), pf.proto)) key = k;
      if (key.empty()) {
        key = pf.series_uid + "|" + std::to_string(candidates.size());
        candidates.push_back(key);
      }
      auto [it, fresh] = stacks.try_emplace(key, pf.proto);
      DicomStack& s = it->second;
      if (!fresh && s.description.empty()) s.description = pf.proto.description;
      ++s.file_count;
      s.slices.insert(s.slices.end(), pf.slices.begin(), pf.slices.end());
      auto& su = sops[key];
      su.insert(su.end(), pf.sop_uids.begin(), pf.sop_uids.end());
    }
    if (control) control->report(double(f + 1) / double(files.size()), "scanning");
  }

  // Name the stacks: the bare UID when a series is one stack, "UID#n" otherwise (volumes first).
  std::map<std::string, std::vector<std::string>> by_series;
  for (auto& [key, s] : stacks) by_series[s.series_uid].push_back(key);
  for (auto& [uid, keys] : by_series) {
    std::stable_sort(keys.begin(), keys.end(), [&](const std::string& a, const std::string& b) {
      const auto &sa = stacks[a], &sb = stacks[b];
      if (sa.localizer != sb.localizer) return !sa.localizer;
      return sa.slices.size() > sb.slices.size();
    });
    for (std::size_t i = 0; i < keys.size(); ++i) {
      DicomStack& s = stacks[keys[i]];
      s.id = keys.size() == 1 ? uid : uid + "#" + std::to_string(i + 1);
      check_stack(s, sops[keys[i]], options);
      if (keys.size() > 1 && !s.localizer)
        s.notes.push_back("series " + uid + " holds " + std::to_string(keys.size()) +
                          " stacks of different orientation or image size");
      // A lost file explains a gap the geometry check sees: name the file first.
      if (auto l = lost.find(uid); l != lost.end() && !s.localizer)
        s.problem = std::to_string(l->second.size()) + " file(s) of this series could not be used (" + l->second.front() +
                    ")" + (s.problem.empty() ? "" : "; " + s.problem);
    }
  }
  // A series whose every file was bad still shows up, so the user sees why it is missing.
  for (auto& [uid, why] : lost)
    if (!by_series.count(uid) && fs::is_directory(path, ec)) {
      DicomStack s = lost_proto[uid];
      s.id = s.series_uid = uid;
      s.file_count = why.size();
      s.problem = "no usable image (" + why.front() + ")";
      stacks.emplace("~" + uid, s);
    }
  for (auto& [key, s] : stacks) scan.stacks.push_back(std::move(s));
  std::stable_sort(scan.stacks.begin(), scan.stacks.end(), [](const DicomStack& a, const DicomStack& b) {
    if (a.series_number != b.series_number) return a.series_number < b.series_number;
    return a.id < b.id;
  });
  return scan;
}

Result<const DicomStack*> select_dicom_stack(const DicomScan& scan, const std::string& id) {
  auto list = [&] {
    // One line: the command line prints errors as a single line.
    std::string o;
    for (const auto& s : scan.stacks) {
      o += (o.empty() ? " " : "; ") + s.id + " (" + (s.modality.empty() ? "?" : s.modality) + ", " +
           std::to_string(s.slices.size()) + " images" + (s.description.empty() ? "" : ", " + s.description) +
           (s.problem.empty() ? "" : ", cannot load") + ")";
    }
    return o + " (rvx series lists the details)";
  };
  if (scan.stacks.empty()) {
    if (scan.skipped.size() == 1 && scan.skipped.front().file == scan.root)
      return Error{scan.root + ": " + scan.skipped.front().reason};
    std::string why = scan.root + ": no DICOM image series found";
    if (!scan.skipped.empty())
      why += " (" + std::to_string(scan.skipped.size()) + " file(s) skipped, e.g. " + scan.skipped.front().file + ": " +
             scan.skipped.front().reason + ")";
    return Error{why};
  }
  if (id.empty()) {
    std::vector<const DicomStack*> volumes;
    for (const auto& s : scan.stacks)
      if (!s.localizer) volumes.push_back(&s);
    if (volumes.size() == 1) return volumes.front();
    if (volumes.empty()) return Error{scan.root + ": only localizer images, no volume series:" + list()};
    return Error{scan.root + ": " + std::to_string(volumes.size()) + " series; choose one with series_uid:" + list()};
  }
  for (const auto& s : scan.stacks)
    if (s.id == id) return &s;
  std::vector<const DicomStack*> by_uid;
  for (const auto& s : scan.stacks)
    if (s.series_uid == id && !s.localizer) by_uid.push_back(&s);
  if (by_uid.size() == 1) return by_uid.front();
  if (by_uid.size() > 1)
    return Error{scan.root + ": series " + id + " holds several stacks; choose one with series_uid:" + list()};
  return Error{scan.root + ": no series '" + id + "'; found:" + list()};
}

Result<Volume> load_dicom_stack(const DicomStack& s, const LoadControl* control) {
  init_dcmtk();
  const std::string where = s.slices.empty() ? s.id : (s.file_count == 1 ? s.slices.front().file : "series " + s.id);
  if (!s.problem.empty()) return Error{where + ": " + s.problem};
  bool checked = false;
  const OutType type = choose_type(s, checked);
  try {
    switch (type) {
      case OutType::u8: return load_as<std::uint8_t>(s, checked, control);
      case OutType::i16: return load_as<std::int16_t>(s, checked, control);
      case OutType::u16: return load_as<std::uint16_t>(s, checked, control);
      case OutType::f32: return load_as<float>(s, false, control);
    }
  } catch (const Overflow&) {
    // Rare: values beyond the 16-bit range after rescaling. Start again in float (the integer
    // buffer is gone by now, so the peak stays one buffer).
    return load_as<float>(s, false, control);
  }
  return Error{where + ": unsupported pixel format"};
}

Result<Volume> load_dicom_slice(const DicomStack& s, std::size_t index) {
  if (index >= s.slices.size()) return Error{"series " + s.id + ": no image " + std::to_string(index + 1)};
  // The stack cut down to one untilted image plane: the loader's own decoding and rescaling.
  DicomStack one = s;
  one.slices = {s.slices[index]};
  one.problem.clear();
  one.tilt_deg = 0.0;
  // Placed from the image's own attributes: a stack refused as a volume has no checked geometry.
  one.geometry.dims = {s.columns, s.rows, 1};
  one.geometry.spacing_mm = {s.column_spacing_mm, s.row_spacing_mm, 1.0};
  one.geometry.origin_mm = s.slices[index].position_mm;
  one.geometry.direction = glm::dmat3(s.row_cosine, s.column_cosine, glm::cross(s.row_cosine, s.column_cosine));
  return load_dicom_stack(one);
}

Result<Volume> read_dicom_volume(const std::string& path, const std::string& series_id, const LoadControl* control,
                                 const DicomOptions& options) {
  auto scan = scan_dicom(path, control, options);
  if (!scan) return Error{scan.error()};
  auto stack = select_dicom_stack(*scan, series_id);
  if (!stack) return Error{stack.error()};
  return load_dicom_stack(**stack, control);
}

}  // namespace rvx
