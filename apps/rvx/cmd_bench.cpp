#include <iostream>

#include "bench/paper_bench.h"
#include "cli/parse.h"
#include "commands.h"
#include "io/atomic_file.h"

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
                 "  --quick    paper sizes only, fewer repetitions (under a minute)\n"
                 "  --data     folder with ch2.nii.gz and ch2bet.nii.gz (default /usr/share/mricron/templates)\n"
                 "Generated head meshes are cached in $RVX_CACHE_DIR, $XDG_CACHE_HOME/rendervox or\n"
                 "~/.cache/rendervox.\n";
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "stability") return bench_stability(args);
  if (args[0] == "peers") return bench_peers(args);
  if (args[0] != "paper") return fail("bench: unknown benchmark '" + args[0] + "' (see rvx bench --help)");
  PaperBenchOptions opt;
  std::string json_path;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--quick") {
      opt.quick = true;
    } else if (args[i] == "--json" && i + 1 < args.size()) {
      json_path = args[++i];
      // Checked before the minutes of work, not after.
      if (auto why = check_output_path(json_path, "json"); !why.empty()) return fail("--json: " + why);
    } else if (args[i] == "--threads" && i + 1 < args.size()) {
      const auto n = parse_int(args[++i]);
      if (!n || *n <= 0 || *n > 1024) return fail("--threads: expected a positive thread count, got '" + args[i] + "'");
      opt.threads = *n;
    } else if (args[i] == "--data" && i + 1 < args.size()) {
      opt.data_dir = args[++i];
    } else {
      return fail("bench paper: unknown or incomplete option '" + args[i] + "'");
    }
  }
  auto result = run_paper_bench(opt, std::cout, std::cerr);
  if (!result) return fail(result.error());
  if (!json_path.empty()) {
    if (auto st = write_text_atomically(json_path, *result + "\n"); !st) return fail(st.error());
    std::cout << "wrote " << json_path << "\n";
  }
  return 0;
}

}  // namespace rvx::cmd
