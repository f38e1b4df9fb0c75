// rvx series DIR [--json]: what DICOM series a folder holds and what is wrong with them.
#include <iostream>

#include "commands.h"
#include "io/dicom_series.h"
#include "progress.h"
#include "volume_json.h"

namespace rvx::cmd {

int series(const Args& args) {
  std::string path;
  bool json = false;
  DicomOptions dicom;
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rvx series DIR [--strict-spacing] [--json]\n"
                   "Scans DIR recursively and lists each DICOM series (UID, modality, description, files,\n"
                   "dims, problems). A UID shown as UID#n is one of several stacks of a series.\n";
      return 0;
    }
    if (a == "--json") json = true;
    else if (a == "--strict-spacing") dicom.strict_spacing = true;
    else if (!a.empty() && a[0] == '-') return fail(a + ": unknown option (see rvx series --help)");
    else if (path.empty()) path = a;
    else return fail(a + ": only one folder may be given");
  }
  if (path.empty()) return fail("series: a DICOM folder or file is required");
  Result<DicomScan> scan = Error{""};
  {
    ProgressBar bar;
    scan = scan_dicom(path, bar.control(), dicom);
  }
  if (!scan) return fail(scan.error_value());

  if (json) {
    nlohmann::json out;
    out["path"] = path;
    out["series"] = nlohmann::json::array();
    for (const auto& s : scan->stacks) {
      nlohmann::json j = s.loadable() ? geometry_json(s.geometry) : nlohmann::json::object();
      if (!s.loadable()) j["dims"] = {s.columns, s.rows, s.slices.size()};
      j["id"] = s.id;
      j["series_uid"] = s.series_uid;
      j["modality"] = s.modality;
      j["description"] = s.description;
      j["series_number"] = s.series_number;
      j["files"] = s.file_count;
      j["images"] = s.slices.size();
      j["localizer"] = s.localizer;
      j["loadable"] = s.loadable();
      j["notes"] = s.notes;
      if (!s.loadable()) j["problem"] = s.problem;
      out["series"].push_back(j);
    }
    out["skipped"] = nlohmann::json::array();
    for (const auto& k : scan->skipped) out["skipped"].push_back({{"file", k.file}, {"reason", k.reason}});
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";  // file names need not be UTF-8
    return 0;
  }
  std::cout << path << ": " << scan->stacks.size() << " series";
  if (!scan->skipped.empty()) std::cout << ", " << scan->skipped.size() << " file(s) skipped";
  std::cout << "\n";
  for (const auto& s : scan->stacks) {
    std::cout << "\n" << s.id << "\n  " << (s.modality.empty() ? "?" : s.modality) << "  #" << s.series_number << "  \""
              << s.description << "\"  " << s.file_count << " file(s), " << s.slices.size() << " image(s)";
    if (s.loadable()) {
      const auto& g = s.geometry;
      std::cout << "  " << g.dims.x << "x" << g.dims.y << "x" << g.dims.z << "  spacing " << g.spacing_mm.x << " x "
                << g.spacing_mm.y << " x " << g.spacing_mm.z << " mm";
    } else if (s.columns > 0) {
      std::cout << "  " << s.columns << "x" << s.rows;
    }
    std::cout << "\n";
    for (const auto& n : s.notes) std::cout << "  note: " << n << "\n";
    if (!s.loadable()) std::cout << "  cannot load: " << s.problem << "\n";
  }
  if (!scan->skipped.empty()) {
    std::cout << "\nskipped:\n";
    for (const auto& k : scan->skipped) std::cout << "  " << k.file << ": " << k.reason << "\n";
  }
  return 0;
}

}  // namespace rvx::cmd
