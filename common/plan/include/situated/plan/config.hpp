// Configuration of the planner (Tani 1996, sections 4.2, 4.3 and 5.2): the cost of eq. (4), the
// steepest descent with momentum of eq. (6), the chaotic steepest descent (CSD) of eqs. (7)-(8),
// and the binary-program searches of the planner bake-off. Plain structs with defaults functions;
// every option that departs from the paper names the paper's behaviour next to it
// (common/plan/README.md lists them with the measurements behind the defaults).
#pragma once

#include <cstdint>
#include <numbers>

namespace situated::plan {

// The distance term E_c of eq. (4).
enum class DistanceCost {
  kSquared,  // E_c = 1/2 sum_{n=1}^{tau} (p-hat^l_n)^2 (the paper)
  kLinear,   // E_c = sum_{n=1}^{tau} p-hat^l_n (proportional to the encoded route length)
};

// What tau minimises at each iteration (section 4.2: "the cost E is computed with changing tau
// from 1 to tau_max ... the tau which shows the minimum cost is taken").
enum class TauRule {
  kFullCost,         // E = eps E_g + gamma E_c + mu E_m (the paper, literally; E_m >= 0 grows with
                     // tau, which pulls tau down to 1 or 2 while the units are not binary)
  kGoalAndDistance,  // eps E_g + gamma E_c (default)
};

// How the motor unit x_n enters the network (the net was trained on x in {0, 1}).
enum class MotorInput {
  kRaw,     // x_n as it is (the paper)
  kClip,    // clamp(x_n, 0, 1); the gradient through it is 0 outside [0, 1] (default)
  kSquash,  // 0.5 + 0.5 tanh(a (x_n - 0.5)) / tanh(a / 2), a = squash_gain: 0 -> 0, 1 -> 1,
            // smooth, bounded to 0.5 +- 0.5 / tanh(a / 2)
};

// The units x_n, n >= tau, that do not enter the cost.
enum class PastTau {
  kNoForce,   // delta x_n = 0 (eq. 5, the paper): under CSD they still move under the resistance R,
              // whose linear part is negative damping (d0 sin + d1 < 0), and drift away
  kBinarise,  // only the binarisation force mu (phi((x_n - 0.5) / T) - x_n) (default)
  kFreeze,    // held where they are, velocity 0
};

// Time integration of eq. (8) (the paper does not say).
enum class Integrator {
  kExplicitEuler,      // x += dt v, then v += dt a(x, v)
  kSemiImplicitEuler,  // v += dt a(x, v), then x += dt v (symplectic for the conservative part; default)
};

// The cost of eq. (4) through the cascade of the forward model.
struct CostConfig {
  int tau_max = 0;          // steps of the cascade, the longest program (>= 1)
  int distance_unit = 0;    // index in p of the local travel distance p^l (0..P-1)
  double eps = 0.0;         // epsilon: weight of the goal term E_g (>= 0)
  double gamma = 0.0;       // gamma: weight of the distance term E_c (>= 0)
  double mu = 0.0;          // mu: weight of the binarisation term E_m (>= 0)
  double temperature = 0.0; // T: steepness of phi((x - 0.5) / T) in E_m, motor units (> 0)
  DistanceCost distance = DistanceCost::kSquared;
  TauRule tau_rule = TauRule::kGoalAndDistance;
  MotorInput motor_input = MotorInput::kClip;
  double squash_gain = 0.0; // a of MotorInput::kSquash, 1 / motor units (> 0)
  // Weight of the travel-distance unit p^l in E_g (the other units weigh 1). The distance
  // into a place depends on the edge the robot arrives by, so a goal image (one p_d) matches
  // the arrivals by other edges badly in that unit: 1 is eq. (4) as written, 0 recognises the
  // goal by what the robot sees there alone.
  double goal_distance_weight = 1.0;
  // Beyond the paper: weight w_c of the goal's context in E_g, + w_c / 2 |c_d - c_tau|^2, when
  // the goal carries one (Problem.goal_context). Two places that look alike (one p_d) differ in
  // the context the model is in there. 0: the paper, the goal by p_d alone.
  double goal_context_weight = 0.0;
};

// The paper's values (section 4.2 and 5.2): tau_max 15, eps 1.0, gamma 0.05, mu 20.0, T 0.05,
// squared distance; distance_unit 3 (p = [lattice address (3); p^l; terminal flag],
// docs/LEARNING.md). Fixes of this project: tau chosen on eps E_g + gamma E_c, x clipped to
// [0, 1] before the network; squash_gain 4 (unused unless kSquash).
CostConfig cost_config_defaults();
// cost_config_defaults() with the paper's literal choices: TauRule::kFullCost, MotorInput::kRaw.
CostConfig cost_config_paper();

// Steepest descent with momentum, eqs. (5)-(6).
struct SdConfig {
  int iterations = 0;          // descent steps (>= 0)
  double eta = 0.0;            // search rate eta of eq. (6) (> 0)
  double alpha = 0.0;          // momentum alpha of eq. (6) (0 <= alpha < 1)
  PastTau past_tau = PastTau::kBinarise;
  double gradient_clip = 0.0;  // each dE/dx_n is clamped to +-gradient_clip; 0 = off
  double x_init_lo = 0.0;      // initial x_n uniform in [x_init_lo, x_init_hi] (motor units)
  double x_init_hi = 0.0;
  std::uint64_t seed = 0;      // draws the initial x_n
  int record_every = 0;        // iterations between records of the search (0 = none)
};

// The paper gives no eta or alpha. eta 0.02, alpha 0.9 (stable for the binarisation well of
// stiffness mu = 20: eta mu < 2 (1 + alpha)); 2,500 iterations (the CSD run of Fig. 10); units past
// tau binarised; gradient clip 20 (= mu: never reached inside [-0.5, 1.5]); initial x uniform in
// [0.4, 0.6] (near the barrier, so that the goal gradient chooses the well); seed 1; no record.
SdConfig sd_config_defaults();
// sd_config_defaults() with the paper's literal choices: PastTau::kNoForce, no gradient clip.
SdConfig sd_config_paper();

// The chaotic steepest descent, eqs. (7)-(8): per motor unit
//   m x'' + [d0 sin(omega t) + d1] x' + d2 x'^2 sgn(x') = -kappa dE/dx_n.
struct CsdConfig {
  int iterations = 0;          // integration steps (>= 0); t = iteration * dt
  double m = 0.0;              // inertia constant (> 0)
  double d0 = 0.0;             // amplitude of the periodic part of the linear resistance
  double d1 = 0.0;             // constant part of the linear resistance (d0 sin + d1 < 0 is negative damping)
  double d2 = 0.0;             // coefficient of the quadratic (positive) damping (>= 0)
  double omega = 0.0;          // angular frequency of the resistance perturbation, rad per unit time (> 0)
  double kappa = 0.0;          // gradient constant: the force is -kappa dE/dx_n (eq. 7) (> 0)
  double dt = 0.0;             // time step per iteration, time units (> 0)
  Integrator integrator = Integrator::kSemiImplicitEuler;
  PastTau past_tau = PastTau::kBinarise;
  double gradient_clip = 0.0;  // each dE/dx_n is clamped to +-gradient_clip before kappa; 0 = off
  double stable_phase = 0.0;   // rad: programs are sampled when omega t crosses this (mod 2 pi)
  double x_init_lo = 0.0;      // initial x_n uniform in [x_init_lo, x_init_hi], velocity 0
  double x_init_hi = 0.0;
  std::uint64_t seed = 0;      // draws the initial x_n
  int record_every = 0;        // iterations between records of the search (0 = none)
};

// The paper's values (section 5.2): m 1.0, d0 0.1, d1 -0.11, d2 3.8, omega 2 pi / 400, kappa 0.001;
// 2,500 iterations (Fig. 10); dt 1 (one iteration per time unit: 400 iterations per cycle, 100
// samples in 40,000 iterations as in section 5.3); stable phase pi / 2 (section 5.3: sin = 1, the
// least negative damping). Fixes: semi-implicit Euler, units past tau binarised, gradient clip 20.
// Initial x uniform in [0.4, 0.6], seed 1, no record.
CsdConfig csd_config_defaults();
// csd_config_defaults() with the paper's literal choices where it has one (PastTau::kNoForce,
// no gradient clip) and explicit Euler.
CsdConfig csd_config_paper();

// Random search over binary programs: `iterations` programs of tau_max fair bits, each scored on
// its best prefix (one lookahead scores every prefix).
struct RandomSearchConfig {
  int iterations = 0;      // programs drawn (>= 1)
  std::uint64_t seed = 0;
};
RandomSearchConfig random_search_config_defaults();  // 2,500 programs, seed 1

// Simulated annealing over binary programs of tau_max bits (best-prefix cost), one uniformly
// chosen bit flipped per move, Metropolis acceptance, temperature geometric from t_start to t_end.
struct AnnealingConfig {
  int iterations = 0;      // moves (>= 1)
  double t_start = 0.0;    // cost units (> 0)
  double t_end = 0.0;      // cost units (0 < t_end <= t_start)
  std::uint64_t seed = 0;  // initial program and moves
};
// 2,500 moves, t_start 0.1, t_end 0.001 (the cost differences between neighbouring programs of a
// trained model are 0.01-0.5), seed 1.
AnnealingConfig annealing_config_defaults();

// Exhaustive search over every binary program of length 1..max_length (a binary tree of
// lookaheads, each node one program: 2^(max_length + 1) - 2 model steps).
struct ExhaustiveConfig {
  int max_length = 0;  // 1..min(tau_max, 20) (the last level holds 2^max_length states: ~40 MB at 17)
};
ExhaustiveConfig exhaustive_config_defaults();  // 15 (the paper's tau_max: 65,534 programs)

// The d2 study of section 5.3 (Figs. 12, 13).
struct D2StudyConfig {
  double d2_first = 0.0;   // first d2
  double d2_step = 0.0;    // spacing of the d2 values (> 0)
  int d2_count = 0;        // how many values (>= 1)
  int iterations = 0;      // CSD iterations per value
};
// d2 = 2.2, 2.6, ..., 5.4 (9 values), 40,000 iterations each (section 5.3).
D2StudyConfig d2_study_config_defaults();

// Each throws std::invalid_argument naming the field.
void validate(const CostConfig& config);
void validate(const SdConfig& config);
void validate(const CsdConfig& config);
void validate(const RandomSearchConfig& config);
void validate(const AnnealingConfig& config);
void validate(const ExhaustiveConfig& config);
void validate(const D2StudyConfig& config);

}  // namespace situated::plan
