// rvx bench stability: the stability report (apps/rvx/bench/stability). Argument handling and
// file writing only.
#include <iostream>

#include "bench/stability.h"
#include "bench_flags.h"
#include "commands.h"

namespace rvx::cmd {

int bench_stability(const Args& args) {
  StabilityOptions opt;
  BenchFlags flags;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rvx bench stability [--json FILE.json] [--quick] [--threads N]\n"
                   "Renders the cases that break ray casters (grazing rays, coincident and intersecting\n"
                   "meshes, surfaces on voxel planes, the camera inside, 1 um slivers, scenes at -700 mm\n"
                   "and extreme zoom, steps 4..1/16 voxel, ERT near 1, non-finite voxels) with every\n"
                   "method and ray-triangle test, and counts odd-parity rays, pixels off the reference\n"
                   "by > 2/255, NaN/Inf pixels and pixels that differ between methods or thread counts.\n"
                   "  --json FILE  write every row and the targets as JSON\n"
                   "  --quick      smaller images, fewer variants\n"
                   "  --threads N  worker threads (compared with one thread; default all cores)\n";
      return 0;
    }
    const BenchFlag parsed = parse_bench_flag(args, i, flags, /*takes_data=*/false);
    if (parsed == BenchFlag::invalid) return 1;
    if (parsed == BenchFlag::other) return fail("bench stability: unknown or incomplete option '" + a + "'");
  }
  opt.quick = flags.quick;
  opt.threads = flags.threads;
  opt.progress = [](const std::string& line) { std::cerr << "  " << line << "\n"; };
  auto rows = run_stability(opt);
  if (!rows) return fail(rows.error());
  std::cout << stability_table(*rows);
  for (const auto& line : stability_verdict(*rows)) std::cout << line << "\n";
  return write_bench_json(flags, stability_json(*rows));
}

}  // namespace rvx::cmd
