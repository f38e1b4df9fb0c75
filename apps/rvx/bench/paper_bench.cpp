#include "bench/paper_bench.h"

#include <ostream>
#include <vector>

#include "bench/paper_measurements.h"
#include "bench/paper_report.h"
#include "bench/paper_scene.h"
#include "render/timing.h"

namespace rvx {

Result<std::string> run_paper_bench(const PaperBenchOptions& opt, std::ostream& out, std::ostream& log) {
  const auto bench_start = Clock::now();
  PaperReport report(out, opt.quick);

  std::vector<std::size_t> face_counts(kPaperFaceCounts.begin(), kPaperFaceCounts.end());
  if (!opt.quick) face_counts.insert(face_counts.end(), kBeyondPaperFaceCounts.begin(), kBeyondPaperFaceCounts.end());
  auto data = load_paper_bench_data(opt.data_dir, face_counts);
  if (!data) return Error{data.error()};
  log << data->mesh_log;
  report.data(*data);

  const PaperBenchSetup setup{*data, paper_bench_camera(paper_bench_scene(data->brain, data->heads.front())),
                              opt.quick, opt.threads, log};
  report.camera(setup.camera);
  MethodRunner runner = make_paper_runner(setup);

  const PaperTableRuns tables = measure_paper_tables(runner, setup);
  report.paper_tables(tables);
  const std::vector<EmbreeBesideGrid> embree = measure_embree_beside_grid(runner, setup);
  report.embree_beside_grid(embree);
  std::vector<GrowthRow> growth;
  if (!opt.quick) {
    report.beyond_paper(measure_beyond_paper(runner, setup, tables));
    growth = measure_growth(runner, setup);
    report.growth(growth);
  }
  report.odd_rays(measure_odd_rays(setup));
  report.targets(tables, embree, growth);
  return report.finish(ms_since(bench_start) / 1000.0);
}

}  // namespace rvx
