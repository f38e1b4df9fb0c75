// `rvx bench` argument handling: bad options fail fast with one line and write nothing. (The
// benchmark itself is timing and runs outside ctest.)
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

struct CommandRun {
  int rc;
  std::string output;
};

CommandRun rvx(const std::string& args) {
  const std::string cmd = std::string(RVX_RVX_EXE) + " " + args + " 2>&1";
  CommandRun r{0, {}};
  FILE* p = popen(cmd.c_str(), "r");
  char buf[512];
  while (p && fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = p ? pclose(p) : -1;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(RvxBench, UsageAndBadOptions) {
  EXPECT_EQ(rvx("bench --help").rc, 0);
  const CommandRun unknown = rvx("bench nosuch");
  EXPECT_EQ(unknown.rc, 1);
  EXPECT_NE(unknown.output.find("unknown benchmark 'nosuch'"), std::string::npos) << unknown.output;
  const CommandRun opt = rvx("bench paper --bogus");
  EXPECT_EQ(opt.rc, 1);
  EXPECT_NE(opt.output.find("--bogus"), std::string::npos);
  const CommandRun ext = rvx("bench paper --json out.txt");
  EXPECT_EQ(ext.rc, 1);
  EXPECT_NE(ext.output.find("must end in .json"), std::string::npos);
  const CommandRun folder = rvx("bench paper --json /nonexistent/dir/out.json");
  EXPECT_EQ(folder.rc, 1);
  EXPECT_NE(folder.output.find("does not exist"), std::string::npos);
}

TEST(RvxBench, StabilityOptions) {
  EXPECT_EQ(rvx("bench stability --help").rc, 0);
  const CommandRun opt = rvx("bench stability --bogus");
  EXPECT_EQ(opt.rc, 1);
  EXPECT_NE(opt.output.find("--bogus"), std::string::npos) << opt.output;
  const CommandRun ext = rvx("bench stability --json out.txt");
  EXPECT_EQ(ext.rc, 1);
  EXPECT_NE(ext.output.find("must end in .json"), std::string::npos) << ext.output;
  const CommandRun threads = rvx("bench stability --threads 0");
  EXPECT_EQ(threads.rc, 1);
  EXPECT_NE(threads.output.find("--threads"), std::string::npos) << threads.output;
}

TEST(RvxBench, MissingDataNamesTheFileAndWritesNoJson) {
  const auto json = std::filesystem::temp_directory_path() / "rvx_bench_cli_test.json";
  std::filesystem::remove(json);
  const CommandRun r = rvx("bench paper --quick --data /nonexistent/templates --json " + json.string());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.output.find("/nonexistent/templates/ch2bet.nii.gz"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(json));
}

}  // namespace
