#include "rt_test_writer.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <cstdio>
#include <stdexcept>

namespace rvx::test {
namespace {

void check(const OFCondition& c, const std::string& what) {
  if (c.bad()) throw std::runtime_error(what + ": " + c.text());
}

void put(DcmItem* item, const DcmTagKey& key, const std::string& value) {
  check(item->putAndInsertString(key, value.c_str()), DcmTag(key).getTagName());
}

DcmItem* append(DcmItem* parent, const DcmTagKey& seq) {
  DcmItem* item = nullptr;
  check(parent->findOrCreateSequenceItem(seq, item, -2), DcmTag(seq).getTagName());
  return item;
}

void header(DcmDataset* d, const std::string& sop_class, const std::string& modality, const std::string& sop) {
  put(d, DCM_SOPClassUID, sop_class);
  put(d, DCM_SOPInstanceUID, sop);
  put(d, DCM_StudyInstanceUID, "1.2.826.0.1.3680043.9.7777");
  put(d, DCM_SeriesInstanceUID, sop + ".1");
  put(d, DCM_Modality, modality);
  put(d, DCM_PatientName, "Test^Phantom");
  put(d, DCM_PatientID, "rvx-test");
}

void save(DcmFileFormat& ff, const std::string& path) {
  check(ff.saveFile(path.c_str(), EXS_LittleEndianExplicit), "save " + path);
}

}  // namespace

void write_rt_plan(const std::string& path, const PlanSpec& spec) {
  DcmFileFormat ff;
  DcmDataset* d = ff.getDataset();
  header(d, spec.sop_class, spec.modality, "1.2.826.0.1.3680043.9.7777.50");
  put(d, DCM_RTPlanLabel, spec.label);
  put(d, DCM_RTPlanGeometry, "PATIENT");
  put(d, DCM_ApprovalStatus, "UNAPPROVED");
  if (!spec.frame_of_reference_uid.empty()) put(d, DCM_FrameOfReferenceUID, spec.frame_of_reference_uid);
  for (const auto& [number, position] : spec.setups) {
    DcmItem* s = append(d, DCM_PatientSetupSequence);
    put(s, DCM_PatientSetupNumber, std::to_string(number));
    if (!position.empty()) put(s, DCM_PatientPosition, position);
  }
  if (spec.write_beam_sequence) {
    // Present even for zero beams when asked for: an empty sequence.
    if (spec.beams.empty()) check(d->insertEmptyElement(DCM_BeamSequence), "beams");
    for (const PlanBeam& b : spec.beams) {
      DcmItem* bi = append(d, DCM_BeamSequence);
      put(bi, DCM_BeamNumber, std::to_string(b.number));
      put(bi, DCM_BeamName, b.name);
      put(bi, DCM_BeamType, b.type);
      put(bi, DCM_RadiationType, b.radiation);
      put(bi, DCM_TreatmentMachineName, b.machine);
      put(bi, DCM_TreatmentDeliveryType, "TREATMENT");
      if (b.sad) put(bi, DCM_SourceAxisDistance, *b.sad);
      if (b.setup) put(bi, DCM_ReferencedPatientSetupNumber, std::to_string(*b.setup));
      for (const PlanDevice& dev : b.devices) {
        DcmItem* di = append(bi, DCM_BeamLimitingDeviceSequence);
        put(di, DCM_RTBeamLimitingDeviceType, dev.type);
        put(di, DCM_NumberOfLeafJawPairs, std::to_string(dev.pairs));
        if (!dev.boundaries.empty()) put(di, DCM_LeafPositionBoundaries, dev.boundaries);
      }
      put(bi, DCM_NumberOfControlPoints,
          std::to_string(b.declared_control_points.value_or(int(b.control_points.size()))));
      for (std::size_t c = 0; c < b.control_points.size(); ++c) {
        const PlanControlPoint& cp = b.control_points[c];
        DcmItem* ci = append(bi, DCM_ControlPointSequence);
        put(ci, DCM_ControlPointIndex, std::to_string(c));
        if (cp.gantry) put(ci, DCM_GantryAngle, *cp.gantry);
        if (cp.collimator) put(ci, DCM_BeamLimitingDeviceAngle, *cp.collimator);
        if (cp.couch) put(ci, DCM_PatientSupportAngle, *cp.couch);
        if (cp.isocenter) put(ci, DCM_IsocenterPosition, *cp.isocenter);
        if (cp.weight) put(ci, DCM_CumulativeMetersetWeight, *cp.weight);
        for (const auto& [type, positions] : cp.positions) {
          DcmItem* pi = append(ci, DCM_BeamLimitingDevicePositionSequence);
          put(pi, DCM_RTBeamLimitingDeviceType, type);
          put(pi, DCM_LeafJawPositions, positions);
        }
      }
    }
  }
  save(ff, path);
}

PlanBeam jaw_plan_beam(int number, const std::string& name, double gantry, double collimator, double couch,
                       const std::string& isocenter, const std::string& jaws) {
  PlanBeam b;
  b.number = number;
  b.name = name;
  b.devices = {{"ASYMX", 1, ""}, {"ASYMY", 1, ""}};
  const auto split = jaws.find('\\', jaws.find('\\') + 1);
  PlanControlPoint cp;
  cp.gantry = std::to_string(gantry);
  cp.collimator = std::to_string(collimator);
  cp.couch = std::to_string(couch);
  cp.isocenter = isocenter;
  cp.weight = "0";
  cp.positions = {{"ASYMX", jaws.substr(0, split)}, {"ASYMY", jaws.substr(split + 1)}};
  PlanControlPoint end;
  end.weight = "1";
  b.control_points = {cp, end};
  return b;
}

void write_rt_struct(const std::string& path, const StructSpec& spec) {
  DcmFileFormat ff;
  DcmDataset* d = ff.getDataset();
  header(d, spec.sop_class, spec.modality, "1.2.826.0.1.3680043.9.7777.60");
  put(d, DCM_StructureSetLabel, spec.label);
  put(d, DCM_StructureSetDate, "20240101");
  put(d, DCM_StructureSetTime, "120000");
  DcmItem* fr = append(d, DCM_ReferencedFrameOfReferenceSequence);
  put(fr, DCM_FrameOfReferenceUID, spec.frame_of_reference_uid);
  for (const StructRoi& r : spec.rois) {
    DcmItem* ri = append(d, DCM_StructureSetROISequence);
    put(ri, DCM_ROINumber, std::to_string(r.number));
    put(ri, DCM_ReferencedFrameOfReferenceUID, r.frame_of_reference_uid.value_or(spec.frame_of_reference_uid));
    put(ri, DCM_ROIName, r.name);
    put(ri, DCM_ROIGenerationAlgorithm, "MANUAL");
  }
  if (spec.write_roi_contours) {
    for (const StructRoi& r : spec.rois) {
      DcmItem* ci = append(d, DCM_ROIContourSequence);
      put(ci, DCM_ReferencedROINumber, std::to_string(r.number));
      if (!r.color.empty()) put(ci, DCM_ROIDisplayColor, r.color);
      for (std::size_t k = 0; k < r.contours.size(); ++k) {
        const StructContour& c = r.contours[k];
        DcmItem* ki = append(ci, DCM_ContourSequence);
        put(ki, DCM_ContourGeometricType, c.type);
        put(ki, DCM_NumberOfContourPoints, std::to_string(c.points.size() / 3));
        put(ki, DCM_ContourNumber, std::to_string(k + 1));
        std::string data;
        for (double v : c.points) {
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.4f", v);
          data += (data.empty() ? "" : "\\") + std::string(buf);
        }
        put(ki, DCM_ContourData, data);
      }
    }
  }
  for (const StructRoi& r : spec.rois) {
    DcmItem* oi = append(d, DCM_RTROIObservationsSequence);
    put(oi, DCM_ObservationNumber, std::to_string(r.number));
    put(oi, DCM_ReferencedROINumber, std::to_string(r.number));
    put(oi, DCM_RTROIInterpretedType, r.interpreted_type);
    put(oi, DCM_ROIInterpreter, "");
  }
  save(ff, path);
}

}  // namespace rvx::test
