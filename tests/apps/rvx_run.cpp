#include "rvx_run.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "test_support.h"

namespace rvx::test {

RvxRun run_rvx(const std::string& args) {
  // Per-process names: ctest runs several of these tests at once.
  static int calls = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(calls++);
  const std::string out = ::testing::TempDir() + "/rvx_stdout_" + tag + ".txt";
  const std::string err = ::testing::TempDir() + "/rvx_stderr_" + tag + ".txt";
  const std::string cmd = std::string(RVX_RVX_EXE) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  RvxRun r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  // The shell reports a command killed by signal N as exit status 128 + N.
  r.crashed = WIFSIGNALED(status) || r.exit_code > 128;
  r.out = read_file(out);
  r.err = read_file(err);
  std::error_code ec;
  std::filesystem::remove(out, ec);
  std::filesystem::remove(err, ec);
  return r;
}

}  // namespace rvx::test
