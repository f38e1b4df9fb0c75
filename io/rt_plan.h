#pragma once
// DICOM RT Plan (RTPLAN) import through DCMTK's dcmrt: the external beams with every control
// point, in IEC 61217 geometry (scene/beam.h). A plan that cannot be read whole (truncated,
// missing a required sequence or value, unknown patient position, values no machine can have)
// is refused with one message naming the file, the beam and the attribute; nothing is loaded
// partially.
//
// Control points: values a control point leaves out are those of the one before (DICOM); the
// first must give gantry, collimator and couch angles, the isocentre and the position of every
// beam limiting device of the beam. Beams without X (or Y) jaws (e.g. an MLCX with Y
// diaphragms) have them at infinity: the MLC bounds the field there.
// Patient position: from the PatientSetupSequence item the beam refers to (or the plan's only
// one); otherwise the CT's; otherwise HFS, with a note.
#include <string>
#include <vector>

#include "scene/beam.h"
#include "scene/result.h"

namespace rvx {

struct RtPlan {
  std::string path;
  std::string label, name;             // RTPlanLabel, RTPlanName
  std::string approval;                // RTApprovalStatus
  std::string frame_of_reference_uid;  // empty when the plan gives none
  std::vector<Beam> beams;             // in file order
  std::vector<std::string> notes;      // what was assumed

  // Distinct treatment machine names of the beams, comma separated.
  std::string machines() const;
};

// `ct_patient_position`: the CT's PatientPosition code, for beams whose set-up the plan lacks
// (empty: none known).
Result<RtPlan> read_rt_plan(const std::string& path, const std::string& ct_patient_position = {});

// Keeps the beams named in `filter`: comma-separated beam names (case-insensitive) or numbers.
// An entry matching no beam is an error listing the plan's beams.
Status filter_beams(RtPlan& plan, const std::string& filter);

// The plan with every beam and control point as JSON (what `rvx plan --json` prints).
std::string rt_plan_json(const RtPlan& plan);
// The same as a readable listing.
std::string rt_plan_text(const RtPlan& plan);

}  // namespace rvx
