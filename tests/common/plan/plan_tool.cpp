// Measurements behind the planner's defaults (a tool, not a test): trains the 10-12-9 model on
// the 5-state toy workspace of toy_env.hpp, then runs the searches on planning tasks whose answer
// is known and prints what they find.
//   plan_tool [key=value ...]
//     goal=3 start=0 seeds=5 iterations=2500 train=4000 d2= kappa= mu= gamma= eps= T=
//     tau_rule=full|goal motor=raw|clip|squash past=none|bin|freeze integ=explicit|semi clip=
//     distance=sq|lin sd_eta= sd_alpha= study=1 verbose=1 paper=1
//     hand=1 (the hand-built model instead of a trained one) gain=20
//     eval=1: every (start, goal) pair, train seeds 1..3 (1 model with hand=1), CSD seeds 1..seeds
#include "toy_env.hpp"

#include "situated/plan/plan.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

using namespace situated;
using namespace situated::plan;

namespace {

std::map<std::string, std::string> parse(int argc, char** argv) {
  std::map<std::string, std::string> m;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "bad argument %s (key=value)\n", a.c_str());
      std::exit(2);
    }
    m[a.substr(0, eq)] = a.substr(eq + 1);
  }
  return m;
}

double num(const std::map<std::string, std::string>& m, const std::string& k, double dflt) {
  const auto it = m.find(k);
  return it == m.end() ? dflt : std::stod(it->second);
}
std::string str(const std::map<std::string, std::string>& m, const std::string& k, const std::string& dflt) {
  const auto it = m.find(k);
  return it == m.end() ? dflt : it->second;
}

}  // namespace

int main(int argc, char** argv) {
  const auto args = parse(argc, argv);
  const int goal = static_cast<int>(num(args, "goal", 3));
  const int start = static_cast<int>(num(args, "start", 0));
  const int seeds = static_cast<int>(num(args, "seeds", 5));
  const bool verbose = num(args, "verbose", 0) != 0;
  const test::ToyEnv env = test::make_toy_env();
  const auto t0 = std::chrono::steady_clock::now();
  const bool hand = num(args, "hand", 0) != 0;
  const rnn::ForwardModel model =
      hand ? test::hand_model(env, num(args, "gain", 20.0))
           : test::train_toy_model(env, static_cast<int>(num(args, "train", 4000)), static_cast<std::uint64_t>(num(args, "train_seed", 1)));
  const double train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Problem problem = hand ? test::hand_problem(env, start, goal) : test::situated_problem(model, env, start, goal, 7);

  CostConfig cc = num(args, "paper", 0) != 0 ? cost_config_paper() : cost_config_defaults();
  CsdConfig csd = num(args, "paper", 0) != 0 ? csd_config_paper() : csd_config_defaults();
  cc.eps = num(args, "eps", cc.eps);
  cc.gamma = num(args, "gamma", cc.gamma);
  cc.mu = num(args, "mu", cc.mu);
  cc.temperature = num(args, "T", cc.temperature);
  if (args.count("tau_rule")) cc.tau_rule = str(args, "tau_rule", "") == "full" ? TauRule::kFullCost : TauRule::kGoalAndDistance;
  if (args.count("distance")) cc.distance = str(args, "distance", "") == "lin" ? DistanceCost::kLinear : DistanceCost::kSquared;
  if (args.count("motor")) {
    const std::string v = str(args, "motor", "");
    cc.motor_input = v == "raw" ? MotorInput::kRaw : v == "clip" ? MotorInput::kClip : MotorInput::kSquash;
  }
  csd.iterations = static_cast<int>(num(args, "iterations", csd.iterations));
  csd.d2 = num(args, "d2", csd.d2);
  csd.kappa = num(args, "kappa", csd.kappa);
  csd.gradient_clip = num(args, "clip", csd.gradient_clip);
  if (args.count("past")) {
    const std::string v = str(args, "past", "");
    csd.past_tau = v == "none" ? PastTau::kNoForce : v == "bin" ? PastTau::kBinarise : PastTau::kFreeze;
  }
  if (args.count("integ")) csd.integrator = str(args, "integ", "") == "explicit" ? Integrator::kExplicitEuler : Integrator::kSemiImplicitEuler;

  if (num(args, "eval", 0) != 0) {
    // every (start, goal) pair of the workspace, models trained from train seeds 1..3, CSD seeds
    // 1..seeds: how often the best sampled program reaches the goal by a shortest route
    int ok = 0, reach = 0, runs = 0;
    double mean_distinct = 0.0;
    for (std::uint64_t ts = 1; ts <= (hand ? 1u : 3u); ++ts) {
      const rnn::ForwardModel m = ts == 1 ? model : test::train_toy_model(env, static_cast<int>(num(args, "train", 4000)), ts);
      for (int s0 = 0; s0 < 5; ++s0)
        for (int g = 0; g < 5; ++g) {
          if (g == s0) continue;
          CostFunction c(m, hand ? test::hand_problem(env, s0, g) : test::situated_problem(m, env, s0, g, 7), cc);
          const int shortest = test::shortest_steps(env, s0, g);
          for (int seed = 1; seed <= seeds; ++seed) {
            csd.seed = static_cast<std::uint64_t>(seed);
            const SearchResult r = run_csd(c, csd);
            ++runs;
            mean_distinct += static_cast<double>(r.programs.size());
            if (r.best < 0) continue;
            const ProgramResult& b = r.programs[static_cast<std::size_t>(r.best)].result;
            const bool at = test::run_program(env, s0, b.program) == g;
            reach += at ? 1 : 0;
            ok += at && b.tau == shortest ? 1 : 0;
          }
        }
    }
    std::printf("eval: %d runs, shortest %.3f, reached %.3f, distinct per run %.2f\n", runs,
                static_cast<double>(ok) / runs, static_cast<double>(reach) / runs, mean_distinct / runs);
    return 0;
  }

  CostFunction cost(model, problem, cc);
  std::printf("trained in %.2f s; start %d goal %d, shortest %d steps\n", train_s, start, goal,
              test::shortest_steps(env, start, goal));
  // lookahead accuracy of the model on every program of length <= 4 from the start
  double worst = 0.0;
  for (int len = 1; len <= 4; ++len)
    for (int b = 0; b < (1 << len); ++b) {
      std::string prog;
      for (int m = 0; m < len; ++m) prog += ((b >> (len - 1 - m)) & 1) ? '1' : '0';
      const ProgramResult r = cost.score(prog);
      const int s = test::run_program(env, start, prog);
      worst = std::max(worst, (r.predicted.col(len - 1) - env.emission[static_cast<std::size_t>(s)]).cwiseAbs().maxCoeff());
    }
  std::printf("worst |p-hat - p| over programs of length <= 4: %.4f\n", worst);
  const ProgramResult ex = exhaustive_search(cost, exhaustive_config_defaults());
  std::printf("exhaustive: %s cost %.5f (E_g %.5f E_c %.4f) reaches %d\n", ex.program.c_str(), ex.terms.total,
              ex.terms.goal, ex.terms.distance, test::run_program(env, start, ex.program));

  int hits = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    csd.seed = static_cast<std::uint64_t>(seed);
    const auto t1 = std::chrono::steady_clock::now();
    const SearchResult r = run_csd(cost, csd);
    const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    const double xmax = r.x.cwiseAbs().maxCoeff();
    std::printf("csd seed %d: %zu samples, %zu distinct, %.2f ms, max|x| %.3f%s\n", seed, r.samples.size(),
                r.programs.size(), ms, xmax, r.diverged ? " DIVERGED" : "");
    if (r.best >= 0) {
      const ProgramResult& b = r.programs[static_cast<std::size_t>(r.best)].result;
      const int s = test::run_program(env, start, b.program);
      const bool ok = s == goal && b.tau == test::shortest_steps(env, start, goal);
      hits += ok ? 1 : 0;
      std::printf("  best %s cost %.5f reaches %d %s\n", b.program.c_str(), b.terms.total, s, ok ? "OK" : "");
    }
    if (verbose) {
      for (const Sample& s : r.samples)
        std::printf("    it %6d tau %2d E %.4f (g %.4f c %.4f m %.4f) -> %s\n", s.iteration, s.tau, s.continuous.total,
                    s.continuous.goal, s.continuous.distance, s.continuous.binarisation,
                    r.programs[static_cast<std::size_t>(s.program)].result.program.c_str());
    }
  }
  std::printf("csd: %d of %d seeds found the shortest program\n", hits, seeds);

  SdConfig sd = sd_config_defaults();
  sd.eta = num(args, "sd_eta", sd.eta);
  sd.alpha = num(args, "sd_alpha", sd.alpha);
  for (int seed = 1; seed <= seeds; ++seed) {
    sd.seed = static_cast<std::uint64_t>(seed);
    const SearchResult r = run_sd(cost, sd);
    const ProgramResult& b = r.programs.front().result;
    std::printf("sd seed %d: %s cost %.5f reaches %d\n", seed, b.program.c_str(), b.terms.total,
                test::run_program(env, start, b.program));
  }
  const ProgramResult rs = random_search(cost, random_search_config_defaults());
  const ProgramResult sa = simulated_annealing(cost, annealing_config_defaults());
  std::printf("random: %s %.5f; annealing: %s %.5f\n", rs.program.c_str(), rs.terms.total, sa.program.c_str(), sa.terms.total);

  if (num(args, "study", 0) != 0) {
    csd.seed = 1;
    const auto t2 = std::chrono::steady_clock::now();
    const D2Study st = d2_study(cost, csd, d2_study_config_defaults());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
    std::printf("d2 study %.2f s:\n", s);
    for (const D2Run& run : st.runs) {
      std::printf("  d2 %.1f: %d samples, %d distinct, best %s %.5f%s\n", run.d2, run.samples, run.distinct,
                  run.best >= 0 ? run.programs[static_cast<std::size_t>(run.best)].result.program.c_str() : "-",
                  run.best >= 0 ? run.programs[static_cast<std::size_t>(run.best)].result.terms.total : 0.0,
                  run.diverged ? " DIVERGED" : "");
    }
  }
  return 0;
}
