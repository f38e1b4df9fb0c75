#pragma once
// One function per `rvx` subcommand; each returns the process exit code.
#include <string>
#include <vector>

#include "scene/result.h"

namespace rvx::cmd {

using Args = std::vector<std::string>;

int render(const Args& args);
int series(const Args& args);
int info(const Args& args);
int convert(const Args& args);
int chart(const Args& args);
int bench(const Args& args);
int plan(const Args& args);
int bench_stability(const Args& args);  // rvx bench stability
int bench_peers(const Args& args);      // rvx bench peers
int bench_beams(const Args& args);      // rvx bench beams

// Prints "rvx: <message>" on stderr and returns 1: every failure is one clear line.
int fail(const std::string& message);
// The same for an error from libs/ or io/, in the command line's terms (fields named as flags).
int fail(const Error& error);

}  // namespace rvx::cmd
