#pragma once
// The flags every `rvx bench` study shares (--quick, --json FILE, --threads N, --data DIR), parsed
// once so that each study's command only adds its own.
#include <cstddef>
#include <string>

#include "commands.h"

namespace rvx::cmd {

struct BenchFlags {
  bool quick = false;
  int threads = 0;        // 0: all cores
  std::string json_path;  // empty: no JSON written
  std::string data_dir;   // empty: the study's default
};

enum class BenchFlag { consumed, other, invalid };

// Consumes the shared flag at args[i] and its value (advancing i), says it is another flag, or
// reports why it is invalid on stderr. `takes_data`: whether this study reads --data.
BenchFlag parse_bench_flag(const Args& args, std::size_t& i, BenchFlags& flags, bool takes_data);

// Writes the study's JSON to flags.json_path when one was given; returns the exit code.
int write_bench_json(const BenchFlags& flags, const std::string& json);

}  // namespace rvx::cmd
