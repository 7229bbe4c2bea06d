// Measures training speed and quality on the synthetic environment (not a test; used to choose
// the defaults of train_config_defaults()). Arguments key=value:
//   mode=1|2|3 iterations=N lr=F momentum=F clip=F init=F seed=N samples=N precision=f|d
//   fsm_seed=N states=N classes=N p=N c=N h=N window=N warmup=N lookahead=N report=N verbose=1
#include "fsm_env.hpp"

#include "situated/rnn/evaluate.hpp"
#include "situated/rnn/train.hpp"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

using namespace situated;
using namespace situated::rnn;

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const std::size_t eq = s.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "argument %s is not key=value\n", argv[i]);
      return 2;
    }
    a[s.substr(0, eq)] = s.substr(eq + 1);
  }
  const auto num = [&](const char* k, double d) { return a.count(k) ? std::atof(a[k].c_str()) : d; };
  TrainConfig cfg = train_config_defaults();
  const int mode = static_cast<int>(num("mode", 1));
  cfg.mode = mode == 2 ? TrainMode::kWarmupClosedLoop
                       : mode == 3 ? TrainMode::kTeacherForced : TrainMode::kClosedLoopFreeC0;
  cfg.iterations = static_cast<int>(num("iterations", cfg.iterations));
  cfg.learning_rate = num("lr", cfg.learning_rate);
  cfg.momentum = num("momentum", cfg.momentum);
  cfg.clip_norm = num("clip", cfg.clip_norm);
  cfg.init_scale = num("init", cfg.init_scale);
  cfg.c0_init = num("c0", cfg.c0_init);
  cfg.window = static_cast<int>(num("window", cfg.window));
  cfg.warmup = static_cast<int>(num("warmup", cfg.warmup));
  cfg.lookahead = static_cast<int>(num("lookahead", cfg.lookahead));
  cfg.seed = static_cast<std::uint64_t>(num("seed", 1));
  cfg.report_every = static_cast<int>(num("report", 1000));
  if (a.count("precision") && a["precision"] == "d") cfg.precision = Precision::kDouble;
  Sizes sizes = sizes_defaults();
  sizes.p = static_cast<int>(num("p", sizes.p));
  sizes.c = static_cast<int>(num("c", sizes.c));
  sizes.hidden = static_cast<int>(num("h", sizes.hidden));
  const int samples = static_cast<int>(num("samples", 193));
  const int states = static_cast<int>(num("states", 6));
  const bool verbose = num("verbose", 0) != 0;

  const test::FsmEnv env = test::make_fsm(states, sizes.p, static_cast<std::uint64_t>(num("fsm_seed", 7)),
                                          static_cast<int>(num("classes", 0)));
  Rng walk_rng(static_cast<std::uint64_t>(num("walk_seed", 11)));
  const Dataset data = test::walk(env, samples, 0, walk_rng);

  const TrainResult r = train(data, sizes, cfg, [&](int it, double loss) {
    if (verbose) std::printf("  it %6d  J %.5f\n", it, loss);
  });
  // Held-out lookahead: 20 walks, 10 samples of entrainment from c = 0.5, then 7 steps ahead.
  double la = 0.0, base = 0.0, one = 0.0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    const Dataset test_walk = test::walk(env, 40, static_cast<int>(walk_rng.below(static_cast<std::uint64_t>(states))), walk_rng);
    const Eigen::VectorXd c_init = Eigen::VectorXd::Constant(sizes.c, 0.5);
    la += lookahead_trial(r.trained.model, test_walk, 0, 10, 7, c_init).mse / trials;
    one += one_step_mse(r.trained.model, test_walk, c_init, 10) / trials;
    base += test::mean_predictor_mse(data, test_walk) / trials;
  }
  int reached = -1;  // first recorded iteration with mse per output unit below 0.01
  for (const TrainRecord& h : r.history) {
    if (h.mse_per_output_unit < 0.01) {
      reached = h.iteration;
      break;
    }
  }
  std::printf("reached0.01 %d ", reached);
  std::printf("mode %d prec %s it %d lr %g mom %g clip %g init %g seed %llu: %.0f it/s  J0 %.4f  J %.5f  mse/unit %.5f  diverged %d | held-out lookahead7 %.5f  one-step %.5f  mean-pred %.5f\n",
              mode, cfg.precision == Precision::kFloat ? "f" : "d", r.iterations, cfg.learning_rate,
              cfg.momentum, cfg.clip_norm, cfg.init_scale, static_cast<unsigned long long>(cfg.seed),
              r.iterations / r.seconds, r.history.front().loss, r.loss, r.mse_per_output_unit,
              r.diverged ? 1 : 0, la, one, base);
  return 0;
}
