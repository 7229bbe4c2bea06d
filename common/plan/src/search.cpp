#include "situated/plan/search.hpp"

#include "situated/core/random.hpp"
#include "situated/plan/detail/cascade.hpp"
#include "situated/plan/detail/dynamics.hpp"

#include <map>
#include <stdexcept>
#include <string>

namespace situated::plan {

Eigen::VectorXd initial_motor_units(int tau_max, double lo, double hi, std::uint64_t seed) {
  if (tau_max < 1) throw std::invalid_argument("plan::initial_motor_units: tau_max must be >= 1");
  Rng rng(seed);
  Eigen::VectorXd x(tau_max);
  for (Eigen::Index n = 0; n < x.size(); ++n) x(n) = rng.uniform(lo, hi);
  return x;
}

namespace {

// The search's bookkeeping outside the iteration's arithmetic: records, samples, distinct programs.
class Book {
 public:
  Book(SearchResult& result, CostFunction& cost, int record_every, int iterations)
      : r_(result), cost_(cost), every_(record_every) {
    if (every_ > 0) {
      const int records = (iterations + every_ - 1) / every_;
      r_.record.iteration.reserve(static_cast<std::size_t>(records));
      r_.record.tau.reserve(static_cast<std::size_t>(records));
      r_.record.terms.reserve(static_cast<std::size_t>(records));
      r_.record.x.resize(cost.tau_max(), records);
    }
  }

  bool recording(int iteration) const { return every_ > 0 && iteration % every_ == 0; }

  void record(int iteration, int tau, const CostTerms& terms, const Eigen::VectorXd& x) {
    const Eigen::Index j = static_cast<Eigen::Index>(r_.record.iteration.size());
    r_.record.iteration.push_back(iteration);
    r_.record.tau.push_back(tau);
    r_.record.terms.push_back(terms);
    r_.record.x.col(j) = x;
  }

  // The program x_0..x_{tau-1} binarised at 0.5, re-scored as binary through the model when new.
  void sample(int iteration, int tau, const CostTerms& continuous, const Eigen::VectorXd& x) {
    const std::string program = binarise(x, tau);
    auto it = index_.find(program);
    if (it == index_.end()) {
      FoundProgram f;
      f.result = cost_.score(program);
      f.first_iteration = iteration;
      r_.evaluations += 1;
      r_.model_steps += f.result.model_steps;
      it = index_.emplace(program, static_cast<int>(r_.programs.size())).first;
      r_.programs.push_back(std::move(f));
      const int k = it->second;
      if (r_.best < 0 || r_.programs[static_cast<std::size_t>(k)].result.terms.total <
                             r_.programs[static_cast<std::size_t>(r_.best)].result.terms.total)
        r_.best = k;
    }
    r_.programs[static_cast<std::size_t>(it->second)].count += 1;
    r_.samples.push_back(Sample{iteration, tau, continuous, it->second});
  }

  void finish() {
    if (every_ > 0) r_.record.x.conservativeResize(Eigen::NoChange, static_cast<Eigen::Index>(r_.record.iteration.size()));
  }

 private:
  SearchResult& r_;
  CostFunction& cost_;
  int every_;
  std::map<std::string, int> index_;
};

Eigen::VectorXd start_units(const CostFunction& cost, const Eigen::VectorXd& x0, double lo, double hi,
                            std::uint64_t seed, const char* who) {
  if (x0.size() == 0) return initial_motor_units(cost.tau_max(), lo, hi, seed);
  if (x0.size() != cost.tau_max())
    throw std::invalid_argument(std::string("plan::") + who + ": x0 has " + std::to_string(x0.size()) +
                                " motor units, tau_max is " + std::to_string(cost.tau_max()));
  if (!x0.allFinite()) throw std::invalid_argument(std::string("plan::") + who + ": x0 has a NaN or infinite value");
  return x0;
}

}  // namespace

SearchResult run_sd(CostFunction& cost, const SdConfig& cfg, const Eigen::VectorXd& x0) {
  validate(cfg);
  const CostConfig& cc = cost.config();
  detail::CostCore& core = cost.core();
  const int k = cost.tau_max();
  SearchResult res;
  res.x = start_units(cost, x0, cfg.x_init_lo, cfg.x_init_hi, cfg.seed, "run_sd");
  res.velocity = Eigen::VectorXd::Zero(k);
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(k);
  Book book(res, cost, cfg.record_every, cfg.iterations);
  for (int i = 0; i < cfg.iterations; ++i) {
    core.forward(res.x);
    const int tau = core.select_tau();
    // eq. (5): dE/dx_n for n < tau through the cascade
    core.gradient(tau, cc.eps, cc.gamma, cc.mu, grad);
    res.evaluations += 1;
    res.model_steps += k;
    res.backward_steps += tau;
    if (book.recording(i)) book.record(i, tau, core.terms(tau), res.x);
    // eq. (6): steepest descent with momentum
    detail::sd_step(cfg, cc.mu, cc.temperature, tau, grad, res.x, res.velocity);
    res.iterations = i + 1;
    if (!res.x.allFinite()) {
      res.diverged = true;
      break;
    }
  }
  if (!res.diverged) {
    // the motor program at the end of the descent: x_0..x_{tau-1}
    core.forward(res.x);
    const int tau = core.select_tau();
    res.evaluations += 1;
    res.model_steps += k;
    book.sample(res.iterations, tau, core.terms(tau), res.x);
  }
  book.finish();
  return res;
}

SearchResult run_csd(CostFunction& cost, const CsdConfig& cfg, const Eigen::VectorXd& x0) {
  validate(cfg);
  const CostConfig& cc = cost.config();
  detail::CostCore& core = cost.core();
  const int k = cost.tau_max();
  SearchResult res;
  res.x = start_units(cost, x0, cfg.x_init_lo, cfg.x_init_hi, cfg.seed, "run_csd");
  res.velocity = Eigen::VectorXd::Zero(k);
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(k);
  Book book(res, cost, cfg.record_every, cfg.iterations);
  long long cycle = detail::stable_phase_cycle(cfg, -cfg.dt);
  for (int i = 0; i < cfg.iterations; ++i) {
    const double t = static_cast<double>(i) * cfg.dt;
    core.forward(res.x);
    const int tau = core.select_tau();
    // eq. (8), right-hand side: dE/dx_n for n < tau through the cascade
    core.gradient(tau, cc.eps, cc.gamma, cc.mu, grad);
    res.evaluations += 1;
    res.model_steps += k;
    res.backward_steps += tau;
    const bool rec = book.recording(i);
    // section 5.3: sample the motor program at the stable phase, omega t = pi / 2 (mod 2 pi)
    const long long c = detail::stable_phase_cycle(cfg, t);
    const bool sample = c > cycle;
    cycle = c;
    if (rec || sample) {
      const CostTerms terms = core.terms(tau);
      if (rec) book.record(i, tau, terms, res.x);
      if (sample) book.sample(i, tau, terms, res.x);
    }
    // eqs. (7)-(8): one step of the chaotic steepest descent
    detail::csd_step(cfg, cc.mu, cc.temperature, t, tau, grad, res.x, res.velocity);
    res.iterations = i + 1;
    if (!res.x.allFinite() || !res.velocity.allFinite()) {
      res.diverged = true;
      break;
    }
  }
  book.finish();
  return res;
}

ProgramResult best_program(const SearchResult& result) {
  if (result.best < 0 || result.programs.empty())
    throw std::invalid_argument("plan::best_program: the search found no program");
  ProgramResult r = result.programs[static_cast<std::size_t>(result.best)].result;
  r.iterations = result.iterations;
  r.evaluations = result.evaluations;
  r.model_steps = result.model_steps;
  return r;
}

}  // namespace situated::plan
