#include "dicom_test_writer.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmdata/dcrleerg.h>
#include <dcmtk/dcmdata/dcrlerp.h>
#include <dcmtk/dcmjpeg/djencode.h>
#include <dcmtk/dcmjpeg/djrplol.h>
#include <dcmtk/dcmjpeg/djrploss.h>
#include <dcmtk/dcmjpls/djencode.h>
#include <dcmtk/dcmjpls/djrparam.h>

#include <cstdio>
#include <mutex>
#include <stdexcept>

namespace rvx::test {
namespace {

std::string ds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

void check(const OFCondition& c, const std::string& what) {
  if (c.bad()) throw std::runtime_error(what + ": " + c.text());
}

}  // namespace

void write_dicom(const std::string& path, const SliceSpec& s) {
  static std::once_flag once;
  std::call_once(once, [] {
    DJEncoderRegistration::registerCodecs();
    DJLSEncoderRegistration::registerCodecs();
    DcmRLEEncoderRegistration::registerCodecs();
  });
  DcmFileFormat ff;
  DcmDataset* d = ff.getDataset();
  const std::string sop = s.sop_uid.empty() ? s.series_uid + "." + std::to_string(s.instance_number) : s.sop_uid;
  auto put = [&](const DcmTagKey& k, const std::string& v) { check(d->putAndInsertString(k, v.c_str()), "put"); };
  const bool multi = s.frames > 1;
  put(DCM_SOPClassUID, s.modality == "RTDOSE" ? UID_RTDoseStorage
                       : multi && !s.frame_positions.empty() ? UID_EnhancedCTImageStorage
                                                              : UID_CTImageStorage);
  put(DCM_SOPInstanceUID, sop);
  put(DCM_StudyInstanceUID, "1.2.826.0.1.3680043.9.7777");
  put(DCM_SeriesInstanceUID, s.series_uid);
  put(DCM_Modality, s.modality);
  put(DCM_SeriesDescription, s.description);
  put(DCM_ImageType, s.image_type);
  put(DCM_SeriesNumber, std::to_string(s.series_number));
  put(DCM_InstanceNumber, std::to_string(s.instance_number));
  put(DCM_FrameOfReferenceUID, s.frame_of_reference_uid);
  if (!s.patient_position.empty()) put(DCM_PatientPosition, s.patient_position);
  const std::string iop = ds(s.row_cosine.x) + "\\" + ds(s.row_cosine.y) + "\\" + ds(s.row_cosine.z) + "\\" +
                          ds(s.column_cosine.x) + "\\" + ds(s.column_cosine.y) + "\\" + ds(s.column_cosine.z);
  auto ipp_text = [&](const glm::dvec3& p) { return ds(p.x) + "\\" + ds(p.y) + "\\" + ds(p.z); };
  const std::string ps = ds(s.row_spacing) + "\\" + ds(s.column_spacing);
  if (s.frame_positions.empty()) {
    if (!s.omit_position) put(DCM_ImagePositionPatient, ipp_text(s.position));
    if (!s.omit_orientation) put(DCM_ImageOrientationPatient, iop);
    put(DCM_PixelSpacing, ps);
  } else {
    // Enhanced multi-frame: orientation and spacing shared, a position per frame.
    DcmItem* shared = nullptr;
    check(d->findOrCreateSequenceItem(DCM_SharedFunctionalGroupsSequence, shared, 0), "shared");
    DcmItem* it = nullptr;
    check(shared->findOrCreateSequenceItem(DCM_PlaneOrientationSequence, it, 0), "orient");
    check(it->putAndInsertString(DCM_ImageOrientationPatient, iop.c_str()), "iop");
    check(shared->findOrCreateSequenceItem(DCM_PixelMeasuresSequence, it, 0), "measures");
    check(it->putAndInsertString(DCM_PixelSpacing, ps.c_str()), "ps");
    if (s.write_rescale) {
      check(shared->findOrCreateSequenceItem(DCM_PixelValueTransformationSequence, it, 0), "pvt");
      check(it->putAndInsertString(DCM_RescaleSlope, ds(s.slope).c_str()), "slope");
      check(it->putAndInsertString(DCM_RescaleIntercept, ds(s.intercept).c_str()), "intercept");
    }
    for (std::size_t f = 0; f < s.frame_positions.size(); ++f) {
      DcmItem* frame = nullptr;
      check(d->findOrCreateSequenceItem(DCM_PerFrameFunctionalGroupsSequence, frame, long(f)), "frame");
      check(frame->findOrCreateSequenceItem(DCM_PlanePositionSequence, it, 0), "pos");
      check(it->putAndInsertString(DCM_ImagePositionPatient, ipp_text(s.frame_positions[f]).c_str()), "ipp");
    }
  }
  if (!s.grid_frame_offsets.empty()) {
    std::string g;
    for (std::size_t f = 0; f < s.grid_frame_offsets.size(); ++f) g += (f ? "\\" : "") + ds(s.grid_frame_offsets[f]);
    put(DCM_GridFrameOffsetVector, g);
    put(DCM_FrameIncrementPointer, "(3004,000c)");
  }
  if (s.slice_thickness > 0.0) put(DCM_SliceThickness, ds(s.slice_thickness));
  if (s.write_rescale && s.frame_positions.empty()) {
    put(DCM_RescaleSlope, ds(s.slope));
    put(DCM_RescaleIntercept, ds(s.intercept));
  }
  if (multi) put(DCM_NumberOfFrames, std::to_string(s.frames));
  check(d->putAndInsertUint16(DCM_Rows, Uint16(s.rows)), "rows");
  check(d->putAndInsertUint16(DCM_Columns, Uint16(s.columns)), "cols");
  check(d->putAndInsertUint16(DCM_SamplesPerPixel, 1), "spp");
  put(DCM_PhotometricInterpretation, "MONOCHROME2");
  check(d->putAndInsertUint16(DCM_BitsAllocated, Uint16(s.bits_allocated)), "ba");
  check(d->putAndInsertUint16(DCM_BitsStored, Uint16(s.bits_allocated)), "bs");
  check(d->putAndInsertUint16(DCM_HighBit, Uint16(s.bits_allocated - 1)), "hb");
  check(d->putAndInsertUint16(DCM_PixelRepresentation, s.is_signed ? 1 : 0), "pr");
  const std::size_t n = std::size_t(s.rows) * s.columns * s.frames;
  if (!s.omit_pixels) {
    if (s.pixels.size() != n) throw std::runtime_error("write_dicom: pixel count mismatch");
    if (s.bits_allocated == 16) {
      std::vector<Uint16> px(n);
      for (std::size_t i = 0; i < n; ++i) px[i] = Uint16(std::int16_t(s.pixels[i]));
      check(d->putAndInsertUint16Array(DCM_PixelData, px.data(), unsigned(n)), "pixels");
    } else {
      std::vector<Uint8> px(n);
      for (std::size_t i = 0; i < n; ++i) px[i] = Uint8(s.pixels[i]);
      check(d->putAndInsertUint8Array(DCM_PixelData, px.data(), unsigned(n)), "pixels");
    }
  }
  E_TransferSyntax xfer = EXS_LittleEndianExplicit;
  switch (s.syntax) {
    case Syntax::explicit_le: break;
    case Syntax::implicit_le: xfer = EXS_LittleEndianImplicit; break;
    case Syntax::explicit_be: xfer = EXS_BigEndianExplicit; break;
    case Syntax::deflated: xfer = EXS_DeflatedLittleEndianExplicit; break;
    case Syntax::rle: {
      DcmRLERepresentationParameter p;
      xfer = EXS_RLELossless;
      check(d->chooseRepresentation(xfer, &p), "rle");
      break;
    }
    case Syntax::jpeg_lossless: {
      DJ_RPLossless p;
      xfer = EXS_JPEGProcess14SV1;
      check(d->chooseRepresentation(xfer, &p), "jpeg lossless");
      break;
    }
    case Syntax::jpeg_ls_lossless: {
      DJLSRepresentationParameter p(2, OFTrue);
      xfer = EXS_JPEGLSLossless;
      check(d->chooseRepresentation(xfer, &p), "jpeg-ls");
      break;
    }
    case Syntax::jpeg_baseline: {
      DJ_RPLossy p(95);
      xfer = EXS_JPEGProcess1;
      check(d->chooseRepresentation(xfer, &p), "jpeg baseline");
      break;
    }
  }
  if (!d->canWriteXfer(xfer)) throw std::runtime_error("write_dicom: cannot encode " + path);
  check(ff.saveFile(path.c_str(), xfer), "save " + path);
}

}  // namespace rvx::test
