#include "bench_flags.h"

#include <iostream>

#include "cli/parse.h"
#include "io/atomic_file.h"

namespace rvx::cmd {

BenchFlag parse_bench_flag(const Args& args, std::size_t& i, BenchFlags& flags, bool takes_data) {
  const std::string& a = args[i];
  const bool has_value = i + 1 < args.size();
  if (a == "--quick") {
    flags.quick = true;
  } else if (a == "--json" && has_value) {
    flags.json_path = args[++i];
    // Checked before the minutes of work, not after.
    if (auto why = check_output_path(flags.json_path, "json"); !why.empty()) {
      fail("--json: " + why);
      return BenchFlag::invalid;
    }
  } else if (a == "--threads" && has_value) {
    const auto n = parse_int(args[++i]);
    if (!n || *n <= 0 || *n > 1024) {
      fail("--threads: expected a positive thread count, got '" + args[i] + "'");
      return BenchFlag::invalid;
    }
    flags.threads = *n;
  } else if (a == "--data" && has_value && takes_data) {
    flags.data_dir = args[++i];
  } else {
    return BenchFlag::other;
  }
  return BenchFlag::consumed;
}

int write_bench_json(const BenchFlags& flags, const std::string& json) {
  if (flags.json_path.empty()) return 0;
  if (auto st = write_text_atomically(flags.json_path, json + "\n"); !st) return fail(st.error());
  std::cout << "wrote " << flags.json_path << "\n";
  return 0;
}

}  // namespace rvx::cmd
