// One RT Plan: DCMTK's parse and dcmrt's IOD read, our beam and control point checks, then what
// a read plan is used for: the JSON and text listings (open field areas), a beam filter and the
// beam surfaces against a fixed 400 mm box around the origin (every shown control point).
#include <cstdint>

#include "fuzz_support.h"
#include "io/rt_plan.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rvx::fuzz::write_scratch("plan.dcm", data, size);
  auto plan = rvx::read_rt_plan(path);
  if (!plan) return 0;
  (void)rvx::rt_plan_json(*plan);
  (void)rvx::rt_plan_text(*plan);
  // Surfaces for the first beams only: each costs up to a few thousand triangles per control
  // point, and later beams exercise the same code.
  for (std::size_t b = 0; b < plan->beams.size() && b < 4; ++b)
    (void)rvx::beam_surface(plan->beams[b], int(b), glm::dvec3(-200.0), glm::dvec3(200.0));
  rvx::RtPlan copy = *plan;
  (void)rvx::filter_beams(copy, "1, " + plan->beams.front().name);
  return 0;
}
