// rvx bench peers: the one-time work, first frames, VTK side by side, CT targets and cost growth
// (apps/rvx/bench/peers_bench). Argument handling and file writing only.
#include <iostream>

#include "bench/peers_bench.h"
#include "cli/parse.h"
#include "commands.h"
#include "io/atomic_file.h"

namespace rvx::cmd {

int bench_peers(const Args& args) {
  PeersBenchOptions opt;
  std::string json_path;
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
    if (a == "--quick") {
      opt.quick = true;
    } else if (a == "--json" && i + 1 < args.size()) {
      json_path = args[++i];
      if (auto why = check_output_path(json_path, "json"); !why.empty()) return fail("--json: " + why);
    } else if (a == "--threads" && i + 1 < args.size()) {
      const auto n = parse_int(args[++i]);
      if (!n || *n <= 0 || *n > 1024) return fail("--threads: expected a positive thread count, got '" + args[i] + "'");
      opt.threads = *n;
    } else if (a == "--only" && i + 1 < args.size()) {
      std::string list = args[++i];
      for (std::size_t at = 0; at <= list.size();) {
        const std::size_t end = std::min(list.find(',', at), list.size());
        const std::string name = list.substr(at, end - at);
        if (name != "one-time" && name != "first-frames" && name != "vtk" && name != "growth")
          return fail("--only: expected one-time, first-frames, vtk or growth, got '" + name + "'");
        opt.only.push_back(name);
        at = end + 1;
      }
    } else if (a == "--data" && i + 1 < args.size()) {
      opt.data_dir = args[++i];
    } else {
      return fail("bench peers: unknown or incomplete option '" + a + "'");
    }
  }
  auto result = run_peers_bench(opt, std::cout, std::cerr);
  if (!result) return fail(result.error());
  if (!json_path.empty()) {
    if (auto st = write_text_atomically(json_path, *result + "\n"); !st) return fail(st.error());
    std::cout << "wrote " << json_path << "\n";
  }
  return 0;
}

}  // namespace rvx::cmd
