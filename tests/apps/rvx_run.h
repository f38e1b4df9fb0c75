#pragma once
// The rvx executable run as a user runs it, from a shell, with what it printed captured.
#include <string>

namespace rvx::test {

struct RvxRun {
  int exit_code = -1;
  bool crashed = false;   // ended by a signal
  std::string out, err;   // standard output, standard error
  // Both streams, for what may be printed on either.
  std::string output() const { return out + err; }
};

// `rvx ARGS`, ARGS as typed on a command line (the shell splits and unquotes them).
RvxRun run_rvx(const std::string& args);

}  // namespace rvx::test
