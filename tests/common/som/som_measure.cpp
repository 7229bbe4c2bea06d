// Measurement behind the training defaults (not a test): trains maps over a grid of settings
// and prints quantisation / topographic error on the training set and on held-out samples,
// and the training time.
//   som_measure [PROFILES.csv] [--dims L] [--side M] [--train N] [--seeds S] [--focus]
// PROFILES.csv: one profile per line, comma-separated (e.g. the range profiles at the branch
// and terminal points of a wander run, in travel order); without it, synthetic clusters of
// profiles. Every fourth row is held out, or with --train N the first N rows train and the rest
// are held out (the later travel). --focus: only the online-rule schedule sweep.
// The defaults in train.hpp were measured on the 400 profiles of
//   situated experiment wander --workspace paper-room --events 400 --seed 7 --out DIR
// (DIR/trajectory_data.json "flow" entries whose t equals an event stamp in DIR/wander.json),
// with --train 50, 100, 193, 200 and the default split, and on the synthetic clusters.
#include "situated/som/som.hpp"

#include "som_test_data.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using situated::som::InitMethod;
using situated::som::TrainConfig;
using situated::som::TrainRule;

Eigen::MatrixXd read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "cannot open %s\n", path.c_str());
    std::exit(1);
  }
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(rows.empty() ? 0 : rows[0].size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
    }
  }
  return m;
}

const char* rule_name(TrainRule r) { return r == TrainRule::kOnline ? "online" : "batch"; }
const char* init_name(InitMethod i) { return i == InitMethod::kLinearPca ? "pca" : "random"; }

struct Row {
  double qe_train = 0, te_train = 0, qe_test = 0, te_test = 0, ms = 0;
};

Row run(const Eigen::MatrixXd& train, const Eigen::MatrixXd& test,
        const situated::som::LatticeShape& shape, const TrainConfig& cfg) {
  const auto t0 = std::chrono::steady_clock::now();
  const situated::som::Codebook cb = situated::som::train(train, shape, cfg);
  const auto t1 = std::chrono::steady_clock::now();
  const situated::som::Quality a = situated::som::quality(cb, train);
  const situated::som::Quality b = situated::som::quality(cb, test);
  return {a.quantisation_error, a.topographic_error, b.quantisation_error, b.topographic_error,
          std::chrono::duration<double, std::milli>(t1 - t0).count()};
}

void print(const char* label, const TrainConfig& c, const std::vector<Row>& rows) {
  Row mean;
  for (const Row& r : rows) {
    mean.qe_train += r.qe_train / static_cast<double>(rows.size());
    mean.te_train += r.te_train / static_cast<double>(rows.size());
    mean.qe_test += r.qe_test / static_cast<double>(rows.size());
    mean.te_test += r.te_test / static_cast<double>(rows.size());
    mean.ms += r.ms / static_cast<double>(rows.size());
  }
  std::printf("%-10s %-6s %-6s ep %4d a %.2f->%.3f s %.2f->%.2f | QE %.4f TE %.3f | held-out QE "
              "%.4f TE %.3f | %.1f ms\n",
              label, rule_name(c.rule), init_name(c.init), c.epochs, c.alpha0, c.alpha1, c.sigma0,
              c.sigma1, mean.qe_train, mean.te_train, mean.qe_test, mean.te_test, mean.ms);
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int train_rows = 0;
  std::uint64_t seeds = 3;
  bool focus = false;
  situated::som::LatticeShape shape = situated::som::lattice_shape_defaults();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dims" && i + 1 < argc) {
      shape.dims = std::atoi(argv[++i]);
    } else if (a == "--side" && i + 1 < argc) {
      shape.side = std::atoi(argv[++i]);
    } else if (a == "--train" && i + 1 < argc) {
      train_rows = std::atoi(argv[++i]);
    } else if (a == "--seeds" && i + 1 < argc) {
      seeds = static_cast<std::uint64_t>(std::atoi(argv[++i]));
    } else if (a == "--focus") {
      focus = true;
    } else {
      path = a;
    }
  }
  Eigen::MatrixXd all;
  if (path.empty()) {
    situated::Rng rng(7);
    std::vector<int> labels;
    all = situated::som::test::cluster_samples(8, 50, 24, 2.5, 0.1, rng, labels);
  } else {
    all = read_csv(path);
  }
  std::vector<Eigen::Index> tr, te;
  for (Eigen::Index i = 0; i < all.rows(); ++i) {
    const bool held_out = train_rows > 0 ? i >= train_rows : i % 4 == 3;
    (held_out ? te : tr).push_back(i);
  }
  const Eigen::MatrixXd train = all(tr, Eigen::all);
  const Eigen::MatrixXd test = all(te, Eigen::all);
  std::printf("%lld samples x %lld (train %lld, held out %lld), lattice %d^%d\n",
              static_cast<long long>(all.rows()), static_cast<long long>(all.cols()),
              static_cast<long long>(train.rows()), static_cast<long long>(test.rows()),
              shape.side, shape.dims);

  // Reference: the initial codebooks alone (zero epochs of training).
  for (const InitMethod init : {InitMethod::kLinearPca, InitMethod::kRandomSamples}) {
    std::vector<Row> rows;
    for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
      const situated::som::Codebook cb = situated::som::initial_codebook(train, shape, init, seed);
      const situated::som::Quality a = situated::som::quality(cb, train);
      const situated::som::Quality b = situated::som::quality(cb, test);
      rows.push_back({a.quantisation_error, a.topographic_error, b.quantisation_error,
                      b.topographic_error, 0.0});
    }
    TrainConfig c = situated::som::train_config_defaults(shape);
    c.init = init;
    c.epochs = 0;
    print("init", c, rows);
  }

  const auto sweep = [&](const char* label, TrainConfig c) {
    std::vector<Row> rows;
    for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
      c.seed = seed;
      rows.push_back(run(train, test, shape, c));
    }
    print(label, c, rows);
  };
  const TrainConfig base = situated::som::train_config_defaults(shape);
  if (focus) {
    for (const int epochs : {50, 100, 200}) {
      for (const double a1 : {0.01, 0.02, 0.05}) {
        for (const double s1 : {0.5, 0.75, 1.0}) {
          TrainConfig c = base;
          c.epochs = epochs;
          c.alpha1 = a1;
          c.sigma1 = s1;
          sweep("focus", c);
        }
      }
    }
    for (const double s1 : {0.5, 0.75, 1.0}) {
      TrainConfig c = base;
      c.rule = TrainRule::kBatch;
      c.epochs = 50;
      c.sigma1 = s1;
      sweep("focus", c);
    }
    return 0;
  }
  for (const TrainRule rule : {TrainRule::kOnline, TrainRule::kBatch}) {
    for (const InitMethod init : {InitMethod::kLinearPca, InitMethod::kRandomSamples}) {
      for (const int epochs : {10, 25, 50, 100, 200, 400}) {
        TrainConfig c = base;
        c.rule = rule;
        c.init = init;
        c.epochs = epochs;
        sweep("epochs", c);
      }
    }
  }
  for (const double a0 : {0.1, 0.3, 0.5, 0.9}) {
    for (const double a1 : {0.001, 0.01, 0.05}) {
      TrainConfig c = base;
      c.alpha0 = a0;
      c.alpha1 = a1;
      sweep("alpha", c);
    }
  }
  for (const TrainRule rule : {TrainRule::kOnline, TrainRule::kBatch}) {
    for (const double s0 : {1.0, 0.25 * shape.side, 0.5 * shape.side, 1.0 * shape.side}) {
      for (const double s1 : {0.25, 0.5, 0.75, 1.0}) {
        TrainConfig c = base;
        c.rule = rule;
        c.sigma0 = s0;
        c.sigma1 = s1;
        sweep("sigma", c);
      }
    }
  }
  return 0;
}
