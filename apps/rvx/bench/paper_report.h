#pragma once
// The paper bench's report: each experiment of bench/paper_measurements as a text table beside
// the paper's figures (Pentium II 300 MHz) where it has them, and the same results in one JSON
// document. Sections are written in the order they are measured.
#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>
#include <vector>

#include "bench/paper_measurements.h"
#include "bench/paper_scene.h"

namespace rvx {

class PaperReport {
 public:
  PaperReport(std::ostream& out, bool quick);

  void data(const PaperBenchData& data);
  void camera(const Camera& camera);
  void paper_tables(const PaperTableRuns& runs);
  void embree_beside_grid(const std::vector<EmbreeBesideGrid>& rows);
  void beyond_paper(const std::vector<BeyondPaperCase>& cases);
  void growth(const std::vector<GrowthRow>& rows);
  void odd_rays(const OddRays& odd);
  // Met or missed, against the seed paper's claims and ours; `growth` empty: not measured.
  void targets(const PaperTableRuns& runs, const std::vector<EmbreeBesideGrid>& embree,
               const std::vector<GrowthRow>& growth);
  // The closing line; returns the JSON document.
  std::string finish(double bench_seconds);

 private:
  std::ostream& out_;
  nlohmann::json json_;
};

}  // namespace rvx
