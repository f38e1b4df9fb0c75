#include <iostream>

#include "bench/paper_bench.h"
#include "bench_flags.h"
#include "commands.h"

namespace rvx::cmd {

int bench(const Args& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << "usage: rvx bench paper [--json FILE.json] [--quick] [--threads N] [--data DIR]\n"
                 "       rvx bench stability [--json FILE.json] [--quick] [--threads N]\n"
                 "  paper   the seed paper's Tables 1 and 2 on the Colin27 brain and head, and beyond\n"
                 "  stability  the cases that break ray casters, counted per method and test (see --help)\n"
                 "       rvx bench peers [--json FILE.json] [--quick] [--threads N] [--data DIR]\n"
                 "  peers   one-time work, first frames, VTK's CPU ray caster side by side (where\n"
                 "          packaging/install-bench-peers.sh installed it), CT targets, cost growth\n"
                 "       rvx bench beams [--json FILE.json] [--quick] [--threads N] [--rounds N]\n"
                 "  beams   radiotherapy beams' cost: a CT-sized head with 0, 1, 4, 9 highlighted beams and a\n"
                 "          60-leaf-pair MLC beam, interleaved (see rvx bench beams --help)\n"
                 "  --quick    paper sizes only, fewer repetitions (under a minute)\n"
                 "  --data     folder with ch2.nii.gz and ch2bet.nii.gz (default /usr/share/mricron/templates)\n"
                 "Generated head meshes are cached in $RVX_CACHE_DIR, $XDG_CACHE_HOME/rendervox or\n"
                 "~/.cache/rendervox.\n";
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "stability") return bench_stability(args);
  if (args[0] == "peers") return bench_peers(args);
  if (args[0] == "beams") return bench_beams(args);
  if (args[0] != "paper") return fail("bench: unknown benchmark '" + args[0] + "' (see rvx bench --help)");
  BenchFlags flags;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const BenchFlag parsed = parse_bench_flag(args, i, flags, /*takes_data=*/true);
    if (parsed == BenchFlag::invalid) return 1;
    if (parsed == BenchFlag::other) return fail("bench paper: unknown or incomplete option '" + args[i] + "'");
  }
  PaperBenchOptions opt;
  opt.quick = flags.quick;
  opt.threads = flags.threads;
  if (!flags.data_dir.empty()) opt.data_dir = flags.data_dir;
  auto result = run_paper_bench(opt, std::cout, std::cerr);
  if (!result) return fail(result.error());
  return write_bench_json(flags, *result);
}

}  // namespace rvx::cmd
