// rvx bench stability: the stability report (apps/rvx/bench/stability). Argument handling and
// file writing only.
#include <iostream>

#include "bench/stability.h"
#include "cli/parse.h"
#include "commands.h"
#include "io/atomic_file.h"

namespace rvx::cmd {

int bench_stability(const Args& args) {
  StabilityOptions opt;
  std::string json_path;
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
    if (a == "--quick") {
      opt.quick = true;
    } else if (a == "--json" && i + 1 < args.size()) {
      json_path = args[++i];
      if (auto why = check_output_path(json_path, "json"); !why.empty()) return fail("--json: " + why);
    } else if (a == "--threads" && i + 1 < args.size()) {
      const auto n = parse_int(args[++i]);
      if (!n || *n <= 0 || *n > 1024) return fail("--threads: expected a positive thread count, got '" + args[i] + "'");
      opt.threads = *n;
    } else {
      return fail("bench stability: unknown or incomplete option '" + a + "'");
    }
  }
  opt.progress = [](const std::string& line) { std::cerr << "  " << line << "\n"; };
  auto rows = run_stability(opt);
  if (!rows) return fail(rows.error());
  std::cout << stability_table(*rows);
  for (const auto& line : stability_verdict(*rows)) std::cout << line << "\n";
  if (!json_path.empty()) {
    if (auto st = write_text_atomically(json_path, stability_json(*rows) + "\n"); !st) return fail(st.error());
    std::cout << "wrote " << json_path << "\n";
  }
  return 0;
}

}  // namespace rvx::cmd
