#include "situated/plan/d2_study.hpp"

#include <utility>

namespace situated::plan {

std::vector<double> d2_values(const D2StudyConfig& study) {
  validate(study);
  std::vector<double> v;
  for (int k = 0; k < study.d2_count; ++k) v.push_back(study.d2_first + k * study.d2_step);
  return v;
}

D2Study d2_study(CostFunction& cost, const CsdConfig& csd, const D2StudyConfig& study) {
  validate(csd);
  D2Study out;
  for (const double d2 : d2_values(study)) {
    CsdConfig cfg = csd;
    cfg.d2 = d2;
    cfg.iterations = study.iterations;
    cfg.record_every = 0;
    SearchResult r = run_csd(cost, cfg);
    D2Run run;
    run.d2 = d2;
    run.samples = static_cast<int>(r.samples.size());
    run.distinct = static_cast<int>(r.programs.size());
    run.sequence.reserve(r.samples.size());
    for (const Sample& s : r.samples) run.sequence.push_back(s.program);
    run.programs = std::move(r.programs);
    run.best = r.best;
    run.diverged = r.diverged;
    out.iterations += r.iterations;
    out.runs.push_back(std::move(run));
  }
  return out;
}

}  // namespace situated::plan
