// rvx bench beams: what radiotherapy beams cost in a frame (apps/rvx/bench/beams_bench).
// Argument handling and file writing only.
#include <iostream>

#include "bench/beams_bench.h"
#include "cli/parse.h"
#include "commands.h"
#include "io/atomic_file.h"
#include "io/volume_io.h"

namespace rvx::cmd {

int bench_beams(const Args& args) {
  BeamsBenchOptions opt;
  std::string json_path, ct_path;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rvx bench beams [--json FILE.json] [--quick] [--threads N] [--rounds N]\n"
                   "Renders a CT-sized head (512x512x300) with 0, 1, 4 and 9 highlighted jaw beams and one\n"
                   "MLC beam of 60 leaf pairs, interleaved, and reports per case the frame (median), the\n"
                   "beams' faces and the share of the frame spent on the beams; target: 4 beams within\n"
                   "15 % of no beams.\n"
                   "  --json FILE  write the cases and the target as JSON\n"
                   "  --quick      a 256x256x150 CT, a 360-pixel view, 5 rounds\n"
                   "  --threads N  worker threads (default all cores)\n"
                   "  --rounds N   interleaved rounds (default 9)\n"
                   "  --write-ct FILE.nii[.gz]  only write the bench's head CT (HU; with --quick the small one),\n"
                   "               e.g. to render it with beams (README, Radiotherapy)\n";
      return 0;
    }
    if (a == "--quick") {
      opt.quick = true;
    } else if (a == "--json" && i + 1 < args.size()) {
      json_path = args[++i];
      if (auto why = check_output_path(json_path, "json"); !why.empty()) return fail("--json: " + why);
    } else if (a == "--write-ct" && i + 1 < args.size()) {
      ct_path = args[++i];
      static constexpr const char* kNifti[] = {"nii", "nii.gz"};
      if (auto why = check_output_path(ct_path, kNifti); !why.empty()) return fail("--write-ct: " + why);
    } else if ((a == "--threads" || a == "--rounds") && i + 1 < args.size()) {
      const auto n = parse_int(args[++i]);
      if (!n || *n <= 0 || *n > 1024) return fail(a + ": expected a positive count, got '" + args[i] + "'");
      (a == "--threads" ? opt.threads : opt.rounds) = *n;
    } else {
      return fail("bench beams: unknown or incomplete option '" + a + "'");
    }
  }
  if (!ct_path.empty()) {
    if (auto st = write_volume_file(ct_path, beams_bench_ct(opt.quick)); !st) return fail(st.error());
    std::cout << "wrote " << ct_path << "\n";
    return 0;
  }
  auto result = run_beams_bench(opt, std::cout, std::cerr);
  if (!result) return fail(result.error());
  if (!json_path.empty()) {
    if (auto st = write_text_atomically(json_path, *result + "\n"); !st) return fail(st.error());
    std::cout << "wrote " << json_path << "\n";
  }
  return 0;
}

}  // namespace rvx::cmd
