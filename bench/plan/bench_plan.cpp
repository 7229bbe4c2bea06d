// situated_bench_plan: the planner kernel's speed on a random 10-12-9 model (the paper's net).
//   plan_2500_ms  one 2,500-iteration CSD run through the 15-step cascade (median of --repeats)
//   d2_study_s    the d2 study of section 5.3: 9 values x 40,000 iterations
// and, as the baseline measured in the same run, the same number of plain model forward steps
// (rnn::lookahead of 15 steps, 2,500 times; its median) with the ratio against it. Wall-clock
// times, and the thread's CPU time beside them (*_cpu_*: what one core spends, less disturbed
// when other processes share the machine).
#include "situated/core/random.hpp"
#include "situated/plan/plan.hpp"
#include "situated/rnn/model.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of this thread, s.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"situated_bench_plan: CSD planning and the d2 study on a random 10-12-9 model"};
  std::string json_path;
  int repeats = 11;
  std::uint64_t seed = 1;
  bool skip_study = false;
  app.add_option("--json", json_path, "write the results to this file");
  app.add_option("--repeats", repeats, "runs of the 2,500-iteration plan and of the baseline (median)")
      ->capture_default_str();
  app.add_option("--seed", seed, "random model, situated state and goal")->capture_default_str();
  app.add_flag("--skip-study", skip_study, "leave out the d2 study");
  CLI11_PARSE(app, argc, argv);
  if (repeats < 1) {
    std::cerr << "--repeats must be >= 1\n";
    return 2;
  }

  using namespace situated;
  const rnn::Sizes sizes = rnn::sizes_defaults();
  Rng rng(seed);
  const rnn::ForwardModel model = rnn::ForwardModel::random(sizes, 1.0, rng);
  plan::Problem problem;
  problem.p0.resize(sizes.p);
  problem.c0.resize(sizes.c);
  problem.goal.resize(sizes.p);
  for (Eigen::Index i = 0; i < sizes.p; ++i) problem.p0(i) = rng.uniform(0.1, 0.9);
  for (Eigen::Index i = 0; i < sizes.c; ++i) problem.c0(i) = rng.uniform(0.1, 0.9);
  for (Eigen::Index i = 0; i < sizes.p; ++i) problem.goal(i) = rng.uniform(0.1, 0.9);
  const plan::CostConfig cc = plan::cost_config_defaults();
  plan::CsdConfig csd = plan::csd_config_defaults();
  plan::CostFunction cost(model, problem, cc);

  // one 2,500-iteration CSD run (the run of Fig. 10), median over repeats (after one warm-up run)
  std::vector<double> plan_ms;
  std::vector<double> plan_cpu_ms;
  int samples = 0;
  long long model_steps = 0;
  plan::run_csd(cost, csd);
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    const plan::SearchResult res = plan::run_csd(cost, csd);
    plan_cpu_ms.push_back(1e3 * (cpu_seconds() - c0));
    plan_ms.push_back(1e3 * seconds_since(t0));
    samples = static_cast<int>(res.samples.size());
    model_steps = res.model_steps;
  }

  // baseline: the same number of plain forward steps of the model, 2,500 lookaheads of tau_max
  const Eigen::VectorXd program = plan::initial_motor_units(cc.tau_max, 0.0, 1.0, seed);
  std::vector<double> base_ms;
  std::vector<double> base_cpu_ms;
  double sink = 0.0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    for (int i = 0; i < csd.iterations; ++i) sink += rnn::lookahead(model, problem.p0, problem.c0, program).p(0, 0);
    base_cpu_ms.push_back(1e3 * (cpu_seconds() - c0));
    base_ms.push_back(1e3 * seconds_since(t0));
  }

  nlohmann::json out;
  out["model"] = "random 10-12-9, init scale 1, seed " + std::to_string(seed);
  out["plan_2500_ms"] = median(plan_ms);
  out["plan_2500_ms_min"] = *std::min_element(plan_ms.begin(), plan_ms.end());
  out["plan_2500_ms_max"] = *std::max_element(plan_ms.begin(), plan_ms.end());
  out["plan_2500_cpu_ms"] = median(plan_cpu_ms);
  out["target_plan_2500_ms"] = 10.0;
  out["plan_2500_samples"] = samples;
  out["plan_2500_model_steps"] = model_steps;
  out["baseline_forward_steps"] = static_cast<long long>(csd.iterations) * cc.tau_max;
  out["baseline_lookahead_ms"] = median(base_ms);
  out["baseline_lookahead_cpu_ms"] = median(base_cpu_ms);
  out["plan_over_baseline"] = median(plan_ms) / median(base_ms);
  out["plan_over_baseline_cpu"] = median(plan_cpu_ms) / median(base_cpu_ms);
  out["us_per_iteration"] = 1e3 * median(plan_ms) / csd.iterations;
  out["cpu_us_per_iteration"] = 1e3 * median(plan_cpu_ms) / csd.iterations;
  out["repeats"] = repeats;

  if (!skip_study) {
    const plan::D2StudyConfig study = plan::d2_study_config_defaults();
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    const plan::D2Study st = plan::d2_study(cost, csd, study);
    const double cpu = cpu_seconds() - c0;
    const double s = seconds_since(t0);
    out["d2_study_s"] = s;
    out["d2_study_cpu_s"] = cpu;
    out["target_d2_study_s"] = 3.0;
    out["d2_study_iterations"] = st.iterations;
    nlohmann::json runs = nlohmann::json::array();
    for (const plan::D2Run& run : st.runs)
      runs.push_back({{"d2", std::round(run.d2 * 1e6) / 1e6}, {"samples", run.samples}, {"distinct", run.distinct}});
    out["d2_study_runs"] = runs;
    // baseline for the study: its number of plain forward steps, timed from the lookahead rate
    out["d2_study_baseline_s"] = 1e-3 * median(base_ms) * static_cast<double>(st.iterations) / csd.iterations;
    out["d2_study_over_baseline"] = s / out["d2_study_baseline_s"].get<double>();
    out["d2_study_over_baseline_cpu"] =
        cpu / (1e-3 * median(base_cpu_ms) * static_cast<double>(st.iterations) / csd.iterations);
  }
  if (sink == 42.0) std::fprintf(stderr, " ");  // keep the baseline loop
  const std::string text = out.dump(2);
  std::cout << text << "\n";
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    if (!f) {
      std::cerr << "cannot write " << json_path << "\n";
      return 1;
    }
    f << text << "\n";
  }
  return 0;
}
