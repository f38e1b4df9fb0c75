#pragma once
// `rvx bench paper`: the seed paper's experiment on real data. The Colin27 brain (ch2bet, cropped
// to its non-zero box) with the outer head surface of ch2 decimated to the paper's 564, 2,296 and
// 9,184 faces, 360x360 viewport, 1,024 cells: Table 1 and Table 2 beside the paper's numbers;
// then beyond the paper (36k, 150k, 1M faces; 720x720 and 1440x1440), Embree 3 all-hits on the
// same rays, and odd-intersection counts of Badouel vs the watertight test.
//
// In parts: bench/paper_scene (the data and the scene), bench/paper_measurements (the timed
// experiments, on bench/method_run), bench/paper_report (text tables and JSON).
#include <iosfwd>
#include <string>

#include "scene/result.h"

namespace rvx {

struct PaperBenchOptions {
  bool quick = false;  // paper sizes only, fewer repetitions
  std::string data_dir = "/usr/share/mricron/templates";
  int threads = 0;     // 0: all cores
};

// Prints the tables to `out` (progress lines to `log`) and returns the results as JSON text.
Result<std::string> run_paper_bench(const PaperBenchOptions& options, std::ostream& out, std::ostream& log);

}  // namespace rvx
