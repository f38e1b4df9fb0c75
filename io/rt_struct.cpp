#include "io/rt_struct.h"

#include "io/dicom_attributes.h"
#include "io/name_selection.h"

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmrt/drtstrct.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace rvx {
namespace {

using dicom::trimmed;

// Distinct colours for ROIs without ROIDisplayColor (golden-angle hues).
glm::vec3 palette(std::size_t n) {
  const float h = std::fmod(0.61803399f * float(n), 1.f) * 6.f;
  const float x = 1.f - std::abs(std::fmod(h, 2.f) - 1.f);
  const glm::vec3 rgb = h < 1 ? glm::vec3(1, x, 0) : h < 2 ? glm::vec3(x, 1, 0) : h < 3 ? glm::vec3(0, 1, x)
                      : h < 4 ? glm::vec3(0, x, 1) : h < 5 ? glm::vec3(x, 0, 1) : glm::vec3(1, 0, x);
  return 0.25f + 0.75f * rgb;
}

}  // namespace

Result<StructureSet> read_rt_struct(const std::string& path) {
  auto file = dicom::load_object(path, {UID_RTStructureSetStorage, "RTSTRUCT", "an RT Structure Set"});
  if (!file) return file.error_value();
  DcmDataset* ds = file.value()->getDataset();
  DRTStructureSetIOD iod;
  if (const OFCondition r = iod.read(*ds); r.bad())
    return Error{path + ": cannot read the RT Structure Set (" + std::string(r.text()) + ")"};

  StructureSet set;
  OFString s;
  iod.getStructureSetLabel(s);
  set.label = trimmed(s);
  auto& frames = iod.getReferencedFrameOfReferenceSequence();
  if (frames.getNumberOfItems() > 0) {
    frames.getItem(0).getFrameOfReferenceUID(s);
    set.frame_of_reference_uid = trimmed(s);
  }

  auto& rois = iod.getStructureSetROISequence();
  if (rois.getNumberOfItems() == 0) return Error{path + ": no StructureSetROISequence (3006,0020): the file declares no ROI"};
  std::map<int, std::size_t> by_number;
  for (std::size_t k = 0; k < rois.getNumberOfItems(); ++k) {
    auto& item = rois.getItem(k);
    Roi roi;
    item.getROINumber(s);
    const std::string number = trimmed(s);
    char* end = nullptr;
    const long n = std::strtol(number.c_str(), &end, 10);
    if (number.empty() || *end != '\0')
      return Error{path + ": StructureSetROISequence item " + std::to_string(k + 1) + " has no valid ROINumber"};
    roi.number = int(n);
    item.getROIName(s);
    roi.name = trimmed(s);
    item.getReferencedFrameOfReferenceUID(s);
    roi.frame_of_reference_uid = trimmed(s).empty() ? set.frame_of_reference_uid : trimmed(s);
    roi.color = palette(k);
    if (!by_number.emplace(roi.number, set.rois.size()).second)
      return Error{path + ": two ROIs have ROINumber " + std::to_string(roi.number)};
    set.rois.push_back(std::move(roi));
  }

  auto& observations = iod.getRTROIObservationsSequence();
  for (std::size_t k = 0; k < observations.getNumberOfItems(); ++k) {
    auto& item = observations.getItem(k);
    item.getReferencedROINumber(s);
    const auto it = by_number.find(std::atoi(trimmed(s).c_str()));
    if (it == by_number.end()) continue;  // an observation of nothing changes nothing drawn
    item.getRTROIInterpretedType(s);
    set.rois[it->second].interpreted_type = trimmed(s);
  }

  auto& contours = iod.getROIContourSequence();
  if (contours.getNumberOfItems() == 0 && ds->tagExists(DCM_ROIContourSequence) == OFFalse)
    return Error{path + ": no ROIContourSequence (3006,0039): the ROIs have no contours"};
  for (std::size_t k = 0; k < contours.getNumberOfItems(); ++k) {
    auto& item = contours.getItem(k);
    item.getReferencedROINumber(s);
    const std::string ref = trimmed(s);
    const auto it = by_number.find(std::atoi(ref.c_str()));
    if (ref.empty() || it == by_number.end())
      return Error{path + ": ROIContourSequence item " + std::to_string(k + 1) + " refers to ROI " +
                   (ref.empty() ? "(none)" : ref) + ", which the StructureSetROISequence does not declare"};
    Roi& roi = set.rois[it->second];
    const std::string who = path + ": ROI " + std::to_string(roi.number) + " '" + roi.name + "'";
    if (item.getROIDisplayColor(s, -1).good() && !trimmed(s).empty()) {
      auto rgb = dicom::parse_decimals(trimmed(s));
      if (!rgb || rgb->size() != 3 || std::any_of(rgb->begin(), rgb->end(), [](double v) { return !(v >= 0 && v <= 255); }))
        return Error{who + ": ROIDisplayColor '" + trimmed(s) + "' is not three values 0..255"};
      roi.color = glm::vec3(float((*rgb)[0] / 255.0), float((*rgb)[1] / 255.0), float((*rgb)[2] / 255.0));
    }
    auto& cs = item.getContourSequence();
    for (std::size_t c = 0; c < cs.getNumberOfItems(); ++c) {
      auto& contour = cs.getItem(c);
      const std::string where = who + " contour " + std::to_string(c + 1);
      contour.getContourGeometricType(s);
      const std::string type = trimmed(s);
      contour.getNumberOfContourPoints(s);
      const std::string count_text = trimmed(s);
      contour.getContourData(s, -1);
      auto data = dicom::parse_decimals(trimmed(s));
      if (!data) return Error{where + ": ContourData is missing or not numbers"};
      if (data->size() % 3 != 0 || (!count_text.empty() && std::size_t(std::atol(count_text.c_str())) * 3 != data->size()))
        return Error{where + ": ContourData holds " + std::to_string(data->size()) + " values, NumberOfContourPoints " +
                     (count_text.empty() ? "(missing)" : count_text) + " needs three per point"};
      if (std::any_of(data->begin(), data->end(), [](double v) { return !std::isfinite(v); }))
        return Error{where + ": ContourData holds a non-finite value"};
      if (type != "CLOSED_PLANAR") {
        if (type != "POINT" && type != "OPEN_PLANAR" && type != "OPEN_NONPLANAR")
          return Error{where + ": unknown ContourGeometricType '" + type + "'"};
        ++roi.point_contours;
        continue;
      }
      std::vector<glm::dvec3> points;
      for (std::size_t p = 0; p + 2 < data->size(); p += 3) points.push_back({(*data)[p], (*data)[p + 1], (*data)[p + 2]});
      if (points.size() < 3) return Error{where + ": a closed contour needs at least 3 points, it has " + std::to_string(points.size())};
      roi.contours.push_back(std::move(points));
    }
  }
  return set;
}

Result<std::vector<Roi>> select_rois(const StructureSet& set, const std::string& filter, const std::string& path) {
  auto listing = [&] {
    std::string names;
    for (const Roi& r : set.rois)
      names += (names.empty() ? "" : ", ") + std::to_string(r.number) + " '" + r.name + "'";
    return names;
  };
  std::vector<Roi> out;
  if (filter.empty()) {
    for (const Roi& r : set.rois)
      if (!r.contours.empty() && r.interpreted_type != "EXTERNAL") out.push_back(r);
    if (out.empty()) return Error{path + ": no ROI with closed contours to draw besides the body outline (ROIs: " + listing() + ")"};
    return out;
  }
  std::set<std::size_t> chosen;
  for (const std::string& entry : selection_entries(filter)) {
    bool found = false;
    for (std::size_t r = 0; r < set.rois.size(); ++r)
      if (selects(entry, set.rois[r].name, set.rois[r].number)) {
        if (set.rois[r].contours.empty())
          return Error{path + ": ROI '" + set.rois[r].name + "' has no closed contours" +
                       (set.rois[r].point_contours ? " (only points or open contours)" : "")};
        chosen.insert(r);
        found = true;
      }
    if (!found) return Error{path + ": no ROI '" + entry + "' (the structure set has " + listing() + ")"};
  }
  if (chosen.empty()) return Error{path + ": the ROI filter names no ROI"};
  for (std::size_t r : chosen) out.push_back(set.rois[r]);
  return out;
}

}  // namespace rvx
