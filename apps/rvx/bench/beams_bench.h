#pragma once
// `rvx bench beams`: what radiotherapy beams cost in a frame. A CT-sized head with 0, 1, 4 and 9
// jaw beams and one 60-leaf-pair MLC beam, all highlighted (surfaces off, so the volume is sampled
// as without beams; 4 beams once more with their surfaces drawn), rendered interleaved (one frame
// of each case per round, so the machine's load drifts alike for all); per case the frame's
// median, the beams' faces, the share of the frame the beams take (its excess over the frame
// without beams) and the caster's ray-triangle share. The target: 4 beams with
// highlighting within 15 % of no beams.
#include <iosfwd>
#include <string>

#include "scene/result.h"
#include "scene/volume.h"

namespace rvx {

struct BeamsBenchOptions {
  bool quick = false;  // a 256 x 256 x 150 CT, a 360-pixel view, fewer rounds
  int threads = 0;     // 0: all cores
  int rounds = 0;      // 0: 9 (quick: 5)
};

// The bench's head CT (HU, int16; 512 x 512 x 300 of 0.45 x 0.45 x 0.6 mm, quick: 256 x 256 x 150
// of 0.9 x 0.9 x 1.2 mm), centred in the axial plane, the brain's middle at z = 30 mm.
Volume beams_bench_ct(bool quick);

// Prints the table to `out` (progress to `log`) and returns the results as JSON text.
Result<std::string> run_beams_bench(const BeamsBenchOptions& options, std::ostream& out, std::ostream& log);

}  // namespace rvx
