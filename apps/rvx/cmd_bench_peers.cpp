// rvx bench peers: the one-time work, first frames, VTK side by side, CT targets and cost growth
// (apps/rvx/bench/peers_bench). Argument handling and file writing only.
#include <iostream>

#include "bench/peers_bench.h"
#include "bench_flags.h"
#include "commands.h"

namespace rvx::cmd {

int bench_peers(const Args& args) {
  PeersBenchOptions opt;
  BenchFlags flags;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rvx bench peers [--json FILE.json] [--quick] [--threads N] [--only LIST] [--data DIR]\n"
                   "One-time work (empty-space bricks, occupancy, prepare_faces against Embree's BVH build),\n"
                   "the first frame of `rvx render --repeat` against its warm frames, our caster beside VTK 9's\n"
                   "vtkFixedPointVolumeRayCastMapper (speed and error against our 1/16-voxel reference; VTK is\n"
                   "skipped with a note where packaging/install-bench-peers.sh did not install it), the CT\n"
                   "targets, and the warm frame's growth with viewport, volume size and step.\n"
                   "  --json FILE  write every number and the targets as JSON\n"
                   "  --quick      fewer repetitions and cases\n"
                   "  --threads N  worker threads for both renderers (default all cores)\n"
                   "  --only LIST  sections, comma-separated: one-time, first-frames, vtk (with the CT\n"
                   "               targets), growth (default all)\n"
                   "  --data DIR   folder with ch2.nii.gz and ch2bet.nii.gz (default /usr/share/mricron/templates)\n";
      return 0;
    }
    const BenchFlag parsed = parse_bench_flag(args, i, flags, /*takes_data=*/true);
    if (parsed == BenchFlag::invalid) return 1;
    if (parsed == BenchFlag::consumed) continue;
    if (a == "--only" && i + 1 < args.size()) {
      std::string list = args[++i];
      for (std::size_t at = 0; at <= list.size();) {
        const std::size_t end = std::min(list.find(',', at), list.size());
        const std::string name = list.substr(at, end - at);
        if (name != "one-time" && name != "first-frames" && name != "vtk" && name != "growth")
          return fail("--only: expected one-time, first-frames, vtk or growth, got '" + name + "'");
        opt.only.push_back(name);
        at = end + 1;
      }
    } else {
      return fail("bench peers: unknown or incomplete option '" + a + "'");
    }
  }
  opt.quick = flags.quick;
  opt.threads = flags.threads;
  if (!flags.data_dir.empty()) opt.data_dir = flags.data_dir;
  auto result = run_peers_bench(opt, std::cout, std::cerr);
  if (!result) return fail(result.error());
  return write_bench_json(flags, *result);
}

}  // namespace rvx::cmd
