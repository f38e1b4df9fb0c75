// rvx plan FILE [--json]: the beams of an RT Plan with every number the viewer uses.
#include <iostream>

#include "commands.h"
#include "io/rt_plan.h"

namespace rvx::cmd {

int plan(const Args& args) {
  std::string path;
  bool json = false;
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rvx plan FILE [--json]\n"
                   "FILE: a DICOM RT Plan. Lists the plan label, treatment machine and each beam: number,\n"
                   "name, type, radiation type, SAD, patient position, beam limiting devices (MLC leaf\n"
                   "boundaries) and every control point (gantry, collimator, couch, table top pitch/roll,\n"
                   "isocentre, jaws X1 X2 Y1 Y2, leaf positions, cumulative meterset weight, open area).\n";
      return 0;
    }
    if (a == "--json") json = true;
    else if (!a.empty() && a[0] == '-') return fail(a + ": unknown option (see rvx plan --help)");
    else if (path.empty()) path = a;
    else return fail(a + ": only one plan may be given");
  }
  if (path.empty()) return fail("plan: an RT Plan file is required");
  auto plan = read_rt_plan(path);
  if (!plan) return fail(plan.error());
  std::cout << (json ? rt_plan_json(*plan) + "\n" : rt_plan_text(*plan));
  return 0;
}

}  // namespace rvx::cmd
