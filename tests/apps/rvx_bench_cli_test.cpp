// `rvx bench` argument handling: bad options fail fast with one line and write nothing. (The
// benchmark itself is timing and runs outside ctest.)
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "rvx_run.h"

namespace {

using rvx::test::run_rvx;
using rvx::test::RvxRun;

TEST(RvxBench, UsageAndBadOptions) {
  EXPECT_EQ(run_rvx("bench --help").exit_code, 0);
  const RvxRun unknown = run_rvx("bench nosuch");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output().find("unknown benchmark 'nosuch'"), std::string::npos) << unknown.output();
  const RvxRun opt = run_rvx("bench paper --bogus");
  EXPECT_EQ(opt.exit_code, 1);
  EXPECT_NE(opt.output().find("--bogus"), std::string::npos);
  const RvxRun ext = run_rvx("bench paper --json out.txt");
  EXPECT_EQ(ext.exit_code, 1);
  EXPECT_NE(ext.output().find("must end in .json"), std::string::npos);
  const RvxRun folder = run_rvx("bench paper --json /nonexistent/dir/out.json");
  EXPECT_EQ(folder.exit_code, 1);
  EXPECT_NE(folder.output().find("does not exist"), std::string::npos);
}

TEST(RvxBench, StabilityOptions) {
  EXPECT_EQ(run_rvx("bench stability --help").exit_code, 0);
  const RvxRun opt = run_rvx("bench stability --bogus");
  EXPECT_EQ(opt.exit_code, 1);
  EXPECT_NE(opt.output().find("--bogus"), std::string::npos) << opt.output();
  const RvxRun ext = run_rvx("bench stability --json out.txt");
  EXPECT_EQ(ext.exit_code, 1);
  EXPECT_NE(ext.output().find("must end in .json"), std::string::npos) << ext.output();
  const RvxRun threads = run_rvx("bench stability --threads 0");
  EXPECT_EQ(threads.exit_code, 1);
  EXPECT_NE(threads.output().find("--threads"), std::string::npos) << threads.output();
}

TEST(RvxBench, BeamsOptions) {
  EXPECT_EQ(run_rvx("bench beams --help").exit_code, 0);
  for (const char* bad : {"--bogus", "--threads 0", "--rounds -2", "--rounds x", "--json out.txt"}) {
    const RvxRun r = run_rvx(std::string("bench beams ") + bad);
    EXPECT_EQ(r.exit_code, 1) << bad;
    const std::string out = r.output();
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  }
  EXPECT_NE(run_rvx("bench beams --rounds 0").output().find("--rounds: expected a positive count"), std::string::npos);
}

TEST(RvxBench, PeersOptions) {
  EXPECT_EQ(run_rvx("bench peers --help").exit_code, 0);
  for (const char* bad : {"--bogus", "--only vtk,nosuch", "--threads 0", "--json out.txt"}) {
    const RvxRun r = run_rvx(std::string("bench peers ") + bad);
    EXPECT_EQ(r.exit_code, 1) << bad;
    const std::string out = r.output();
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  }
  EXPECT_NE(run_rvx("bench peers --only nosuch").output().find("--only"), std::string::npos);
  const auto json = std::filesystem::temp_directory_path() / "rvx_bench_peers_cli_test.json";
  std::filesystem::remove(json);
  const RvxRun missing = run_rvx("bench peers --quick --data /nonexistent/templates --json " + json.string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output().find("/nonexistent/templates/ch2bet.nii.gz"), std::string::npos) << missing.output();
  EXPECT_FALSE(std::filesystem::exists(json));
}

TEST(RvxBench, MissingDataNamesTheFileAndWritesNoJson) {
  const auto json = std::filesystem::temp_directory_path() / "rvx_bench_cli_test.json";
  std::filesystem::remove(json);
  const RvxRun r = run_rvx("bench paper --quick --data /nonexistent/templates --json " + json.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output().find("/nonexistent/templates/ch2bet.nii.gz"), std::string::npos) << r.output();
  EXPECT_FALSE(std::filesystem::exists(json));
}

// --head-mesh checks its output before any work, and names the missing data.
TEST(RvxBench, HeadMeshOutputAndMissingData) {
  const RvxRun ext = run_rvx("bench paper --head-mesh head.txt");
  EXPECT_EQ(ext.exit_code, 1);
  EXPECT_NE(ext.err.find("--head-mesh must end in"), std::string::npos) << ext.err;
  EXPECT_NE(run_rvx("bench paper --head-mesh /nonexistent/dir/head.off").err.find("does not exist"), std::string::npos);
  const auto out = std::filesystem::temp_directory_path() / "rvx_bench_cli_head.off";
  std::filesystem::remove(out);
  const RvxRun missing = run_rvx("bench paper --data /nonexistent/templates --head-mesh " + out.string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/nonexistent/templates/ch2.nii.gz"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Counts are whole decimal numbers: trailing junk, signs, hexadecimal and fractions are refused
// before any work.
TEST(RvxBench, StrictThreadCount) {
  for (const char* threads : {"4x", "0x4", "+4", "2.5", "0", "-1", ""}) {
    const RvxRun r = run_rvx(std::string("bench paper --quick --data /nonexistent/templates --threads '") + threads + "'");
    EXPECT_EQ(r.exit_code, 1) << threads;
    EXPECT_NE(r.err.find("--threads: expected a positive thread count"), std::string::npos) << threads << ": " << r.err;
  }
}

}  // namespace
