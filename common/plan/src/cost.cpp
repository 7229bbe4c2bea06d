#include "situated/plan/cost.hpp"

#include "situated/plan/detail/cascade.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace situated::plan {

namespace {

void check_vector(const char* field, const Eigen::VectorXd& v, int expected, const char* what) {
  if (v.size() != expected)
    throw std::invalid_argument(std::string("plan::Problem.") + field + " has " +
                                std::to_string(v.size()) + " values, the model's " + what + " is " +
                                std::to_string(expected));
  if (!v.allFinite())
    throw std::invalid_argument(std::string("plan::Problem.") + field + " has a NaN or infinite value");
}

}  // namespace

void validate(const Problem& problem, const rnn::Sizes& sizes) {
  rnn::validate(sizes);
  check_vector("p0", problem.p0, sizes.p, "P");
  check_vector("c0", problem.c0, sizes.c, "C");
  check_vector("goal", problem.goal, sizes.p, "P");
  if (problem.goal_context.size() != 0) check_vector("goal_context", problem.goal_context, sizes.c, "C");
}

CostFunction::CostFunction(const rnn::ForwardModel& model, const Problem& problem,
                           const CostConfig& config)
    : model_(model), problem_(problem), config_(config) {
  validate(config_);
  const rnn::Sizes& s = model_.sizes();
  validate(problem_, s);
  if (config_.distance_unit >= s.p)
    throw std::invalid_argument("plan::CostConfig.distance_unit must be < P = " + std::to_string(s.p) +
                                " (got " + std::to_string(config_.distance_unit) + ")");
  core_ = std::make_unique<detail::CostCore>(
      detail::make_cascade(s.p, s.c, s.hidden, model_.w1(), model_.b1(), model_.w2(), model_.b2(),
                           problem_.p0, problem_.c0, config_.tau_max),
      config_, problem_.goal, problem_.goal_context);
}

CostFunction::~CostFunction() = default;
CostFunction::CostFunction(CostFunction&&) noexcept = default;
CostFunction& CostFunction::operator=(CostFunction&&) noexcept = default;

int CostFunction::forward(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != config_.tau_max)
    throw std::invalid_argument("plan::CostFunction: x has " + std::to_string(x.size()) +
                                " motor units, tau_max is " + std::to_string(config_.tau_max));
  if (!x.allFinite()) throw std::invalid_argument("plan::CostFunction: x has a NaN or infinite value");
  core_->forward(x);
  return core_->select_tau();
}

Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> CostFunction::predicted() const {
  return core_->predicted();
}

const Eigen::VectorXd& CostFunction::criterion() const { return core_->criterion(); }

namespace {
void check_tau(int tau, int forwarded) {
  if (tau < 1 || tau > forwarded)
    throw std::invalid_argument("plan::CostFunction: tau " + std::to_string(tau) +
                                " outside 1.." + std::to_string(forwarded));
}
}  // namespace

CostTerms CostFunction::terms(int tau) const {
  check_tau(tau, core_->forwarded());
  return core_->terms(tau);
}

void CostFunction::gradient(int tau, Eigen::Ref<Eigen::VectorXd> grad) {
  check_tau(tau, core_->forwarded());
  if (grad.size() != config_.tau_max)
    throw std::invalid_argument("plan::CostFunction::gradient: grad must have tau_max entries");
  core_->gradient(tau, config_.eps, config_.gamma, config_.mu, grad);
}

TermGradients CostFunction::term_gradients(int tau) {
  check_tau(tau, core_->forwarded());
  const Eigen::Index k = config_.tau_max;
  TermGradients g{Eigen::VectorXd(k), Eigen::VectorXd(k), Eigen::VectorXd(k)};
  core_->gradient(tau, 1.0, 0.0, 0.0, g.goal);
  core_->gradient(tau, 0.0, 1.0, 0.0, g.distance);
  core_->gradient(tau, 0.0, 0.0, 1.0, g.binarisation);
  return g;
}

CostTerms CostFunction::cost(const Eigen::Ref<const Eigen::VectorXd>& x, int tau) {
  forward(x);
  return terms(tau);
}

namespace {
void check_program(const std::string& program, int tau_max) {
  if (program.empty() || static_cast<int>(program.size()) > tau_max)
    throw std::invalid_argument("plan: program length " + std::to_string(program.size()) +
                                " outside 1..tau_max = " + std::to_string(tau_max));
  for (const char ch : program)
    if (ch != '0' && ch != '1')
      throw std::invalid_argument("plan: program \"" + program + "\" has a character other than 0 and 1");
}
}  // namespace

ProgramResult CostFunction::score(const std::string& program) {
  check_program(program, config_.tau_max);
  const int tau = static_cast<int>(program.size());
  const Eigen::VectorXd x = program_units(program, config_.tau_max);
  core_->forward(x, tau);
  ProgramResult r;
  r.program = program;
  r.tau = tau;
  r.terms = core_->terms(tau, true);
  r.predicted = core_->predicted().leftCols(tau);
  r.evaluations = 1;
  r.model_steps = tau;
  return r;
}

ProgramResult CostFunction::score_best_prefix(const std::string& program) {
  check_program(program, config_.tau_max);
  const int len = static_cast<int>(program.size());
  const Eigen::VectorXd x = program_units(program, config_.tau_max);
  core_->forward(x, len);
  const int tau = core_->select_prefix();
  ProgramResult r;
  r.program = program.substr(0, static_cast<std::size_t>(tau));
  r.tau = tau;
  r.terms = core_->terms(tau, true);
  r.predicted = core_->predicted().leftCols(tau);
  r.evaluations = 1;
  r.model_steps = len;
  return r;
}

std::string binarise(const Eigen::Ref<const Eigen::VectorXd>& x, int length) {
  std::string s(static_cast<std::size_t>(length), '0');
  for (int n = 0; n < length; ++n)
    if (x(n) >= 0.5) s[static_cast<std::size_t>(n)] = '1';
  return s;
}

Eigen::VectorXd program_units(const std::string& program, int size) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size);
  for (std::size_t n = 0; n < program.size() && static_cast<Eigen::Index>(n) < size; ++n)
    x(static_cast<Eigen::Index>(n)) = program[n] == '1' ? 1.0 : 0.0;
  return x;
}

}  // namespace situated::plan
