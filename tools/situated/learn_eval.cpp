#include "learn_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace situated::tools::learn_eval {

double mse(const std::vector<Vec>& a, const std::vector<Vec>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("mse: sequences of different length");
  double sum = 0.0;
  size_t n = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].size() != b[k].size()) throw std::invalid_argument("mse: vectors of different size");
    for (size_t i = 0; i < a[k].size(); ++i) {
      const double d = a[k][i] - b[k][i];
      sum += d * d;
      ++n;
    }
  }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

Vec mean_p(const std::vector<Step>& steps) {
  if (steps.empty()) return {};
  Vec m(steps.front().p.size(), 0.0);
  for (const Step& s : steps)
    for (size_t i = 0; i < m.size(); ++i) m[i] += s.p[i];
  for (double& v : m) v /= static_cast<double>(steps.size());
  return m;
}

Memoryless::Memoryless(const std::vector<Step>& training, std::vector<int> key_units)
    : key_units_(std::move(key_units)), mean_(mean_p(training)) {
  for (size_t k = 0; k + 1 < training.size(); ++k) {
    const Vec key = key_of(training[k].p);
    auto it = std::find_if(entries_.begin(), entries_.end(),
                           [&](const Entry& e) { return e.x == training[k].x && e.key == key; });
    if (it == entries_.end()) {
      entries_.push_back({key, training[k].x, Vec(training[k + 1].p.size(), 0.0), 0});
      it = entries_.end() - 1;
    }
    for (size_t i = 0; i < it->next_sum.size(); ++i) it->next_sum[i] += training[k + 1].p[i];
    ++it->count;
  }
}

Vec Memoryless::key_of(const Vec& p) const {
  Vec key;
  for (int u : key_units_) {
    if (u < 0 || static_cast<size_t>(u) >= p.size()) throw std::invalid_argument("memoryless: key unit out of range");
    key.push_back(std::round(p[static_cast<size_t>(u)] * 1000.0) / 1000.0);
  }
  return key;
}

Vec Memoryless::predict(const Vec& p, int x) const {
  const Vec key = key_of(p);
  const Entry* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Entry& e : entries_) {
    if (e.x != x) continue;
    double d = 0.0;
    for (size_t i = 0; i < key.size(); ++i) d += (e.key[i] - key[i]) * (e.key[i] - key[i]);
    if (d < best_d) {
      best_d = d;
      best = &e;
    }
  }
  if (best == nullptr) return mean_;
  Vec out = best->next_sum;
  for (double& v : out) v /= best->count;
  return out;
}

std::vector<Vec> Memoryless::lookahead(const Vec& p0, const std::vector<int>& program) const {
  std::vector<Vec> out;
  Vec p = p0;
  for (int x : program) {
    p = predict(p, x);
    out.push_back(p);
  }
  return out;
}

int steps_to_situate(const std::vector<Vec>& errors, double threshold, int successes) {
  int streak = 0;
  for (size_t j = 1; j < errors.size(); ++j) {
    const double worst = errors[j].empty() ? std::numeric_limits<double>::infinity()
                                           : *std::max_element(errors[j].begin(), errors[j].end());
    streak = worst < threshold ? streak + 1 : 0;
    if (streak >= successes) return static_cast<int>(j) + 1;
  }
  return 0;
}

std::vector<Vec> memoryless_errors(const Memoryless& m, const std::vector<Step>& travel) {
  std::vector<Vec> errors(travel.size());
  for (size_t j = 1; j < travel.size(); ++j) {
    const Vec pred = m.predict(travel[j - 1].p, travel[j - 1].x);
    for (size_t i = 0; i < pred.size(); ++i) errors[j].push_back(std::abs(travel[j].p[i] - pred[i]));
  }
  return errors;
}

}  // namespace situated::tools::learn_eval
