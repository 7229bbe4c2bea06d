#include "attractor_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace situated::tools::attractor_eval {

namespace {

void check_pair(const Points& a, const Points& b, const char* what) {
  if (a.cols() == 0 || b.cols() == 0) throw std::invalid_argument(std::string(what) + ": an empty point set");
  if (a.rows() != b.rows())
    throw std::invalid_argument(std::string(what) + ": points of " + std::to_string(a.rows()) + " and " +
                                std::to_string(b.rows()) + " dimensions");
}

// Per column of `from`, the distance to the nearest column of `to` (brute force).
std::vector<double> nearest(const Points& from, const Points& to) {
  std::vector<double> d(static_cast<size_t>(from.cols()));
  for (Eigen::Index i = 0; i < from.cols(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < to.cols(); ++j) best = std::min(best, (from.col(i) - to.col(j)).squaredNorm());
    d[static_cast<size_t>(i)] = std::sqrt(best);
  }
  return d;
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

double rms_radius(const Points& pts) {
  if (pts.cols() < 2) return 0.0;
  // RMS distance from the centroid: sqrt(mean_n |x_n - mean(x)|^2).
  const Eigen::VectorXd centroid = pts.rowwise().mean();
  return std::sqrt((pts.colwise() - centroid).colwise().squaredNorm().mean());
}

SetDistance set_distance(const Points& a, const Points& b) {
  check_pair(a, b, "set_distance");
  // Mean nearest-neighbour distance both ways, and the Hausdorff distance
  // max(max_a min_b |a - b|, max_b min_a |a - b|).
  const std::vector<double> ab = nearest(a, b), ba = nearest(b, a);
  SetDistance s;
  s.mean_nn_ab = mean(ab);
  s.mean_nn_ba = mean(ba);
  s.mean_nn = 0.5 * (s.mean_nn_ab + s.mean_nn_ba);
  s.hausdorff = std::max(*std::max_element(ab.begin(), ab.end()), *std::max_element(ba.begin(), ba.end()));
  return s;
}

double pointwise_distance(const Points& a, const Points& b) {
  check_pair(a, b, "pointwise_distance");
  if (a.cols() != b.cols()) throw std::invalid_argument("pointwise_distance: orbits of different lengths");
  // Mean over n of the Euclidean distance |a_n - b_n|.
  return (a - b).colwise().norm().mean();
}

CorrelationConfig correlation_config_defaults() { return {}; }

CorrelationDimension correlation_dimension(const Points& pts_in, const CorrelationConfig& cfg) {
  if (!(cfg.q_lo > 0.0 && cfg.q_lo < cfg.q_hi && cfg.q_hi < 1.0))
    throw std::invalid_argument("correlation_dimension: need 0 < q_lo < q_hi < 1");
  if (cfg.radii < 2) throw std::invalid_argument("correlation_dimension: radii >= 2");
  if (cfg.max_points < 3) throw std::invalid_argument("correlation_dimension: max_points >= 3");
  if (pts_in.cols() < 3) throw std::invalid_argument("correlation_dimension: fewer than 3 points");
  // An evenly thinned set when it is larger than max_points.
  const Eigen::Index n_all = pts_in.cols();
  const Eigen::Index n = std::min<Eigen::Index>(n_all, cfg.max_points);
  Eigen::MatrixXd pts(pts_in.rows(), n);
  for (Eigen::Index i = 0; i < n; ++i) pts.col(i) = pts_in.col(i * n_all / n);

  // All pair distances |x_i - x_j|, i < j, sorted: C(r) = #{d_ij <= r} / #pairs.
  std::vector<double> d;
  d.reserve(static_cast<size_t>(n * (n - 1) / 2));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) d.push_back((pts.col(i) - pts.col(j)).norm());
  std::sort(d.begin(), d.end());
  const double m = static_cast<double>(d.size());
  auto c_of = [&](double r) {
    return static_cast<double>(std::upper_bound(d.begin(), d.end(), r) - d.begin()) / m;
  };
  auto quantile = [&](double q) { return d[std::min(d.size() - 1, static_cast<size_t>(q * m))]; };

  CorrelationDimension out;
  out.points = static_cast<int>(n);
  out.coincident_pairs = c_of(cfg.zero);
  double r_lo = quantile(cfg.q_lo);
  const double r_hi = quantile(cfg.q_hi);
  if (r_hi > cfg.zero && r_lo <= cfg.zero) r_lo = *std::upper_bound(d.begin(), d.end(), cfg.zero);
  if (r_hi <= cfg.zero || r_lo >= r_hi) {
    // At the fitted shares the pairs coincide: a finite set, dimension 0.
    out.r_lo = out.r_hi = r_hi;
    out.fit_r2 = 1.0;
    out.r = {r_hi};
    out.c = {c_of(r_hi)};
    return out;
  }
  out.r_lo = r_lo;
  out.r_hi = r_hi;
  // Grassberger-Procaccia: the slope of log C(r) against log r, least squares over log-spaced r.
  const int k = cfg.radii;
  Eigen::VectorXd lr(k), lc(k);
  for (int i = 0; i < k; ++i) {
    const double r = r_lo * std::pow(r_hi / r_lo, static_cast<double>(i) / (k - 1));
    out.r.push_back(r);
    out.c.push_back(c_of(r));
    lr(i) = std::log(r);
    lc(i) = std::log(out.c.back());
  }
  const Eigen::VectorXd xr = lr.array() - lr.mean();
  const Eigen::VectorXd yc = lc.array() - lc.mean();
  const double sxx = xr.squaredNorm(), syy = yc.squaredNorm(), sxy = xr.dot(yc);
  out.dimension = sxy / sxx;
  out.fit_r2 = syy > 0.0 ? (sxy * sxy) / (sxx * syy) : 1.0;
  return out;
}

Clusters leader_clusters(const Points& pts, double radius, int rounds) {
  if (!(radius > 0.0)) throw std::invalid_argument("leader_clusters: radius must be > 0");
  Clusters out;
  const Eigen::Index n = pts.cols();
  out.assignment.assign(static_cast<size_t>(n), 0);
  if (n == 0) {
    out.centres.resize(pts.rows(), 0);
    return out;
  }
  // Leader clustering: a point farther than radius from every leader becomes a leader.
  std::vector<Eigen::VectorXd> centres;
  for (Eigen::Index i = 0; i < n; ++i) {
    bool near = false;
    for (const Eigen::VectorXd& c : centres)
      if ((pts.col(i) - c).norm() <= radius) {
        near = true;
        break;
      }
    if (!near) centres.emplace_back(pts.col(i));
  }
  // Then k-means style: nearest centre, centre = mean of its points, until stable.
  std::vector<int> assign(static_cast<size_t>(n), -1);
  for (int round = 0; round < std::max(1, rounds); ++round) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      int best = 0;
      double bd = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < centres.size(); ++k) {
        const double dk = (pts.col(i) - centres[k]).squaredNorm();
        if (dk < bd) {
          bd = dk;
          best = static_cast<int>(k);
        }
      }
      if (assign[static_cast<size_t>(i)] != best) changed = true;
      assign[static_cast<size_t>(i)] = best;
    }
    std::vector<Eigen::VectorXd> sums(centres.size(), Eigen::VectorXd::Zero(pts.rows()));
    std::vector<int> counts(centres.size(), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums[static_cast<size_t>(assign[static_cast<size_t>(i)])] += pts.col(i);
      ++counts[static_cast<size_t>(assign[static_cast<size_t>(i)])];
    }
    for (size_t k = 0; k < centres.size(); ++k)
      if (counts[k] > 0) centres[k] = sums[k] / counts[k];
    if (!changed) break;
  }
  // Empty clusters dropped, the rest sorted by size.
  std::vector<int> count(centres.size(), 0);
  for (int a : assign) ++count[static_cast<size_t>(a)];
  std::vector<int> order;
  for (size_t k = 0; k < centres.size(); ++k)
    if (count[k] > 0) order.push_back(static_cast<int>(k));
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return count[static_cast<size_t>(a)] > count[static_cast<size_t>(b)]; });
  std::vector<int> rank(centres.size(), -1);
  out.centres.resize(pts.rows(), static_cast<Eigen::Index>(order.size()));
  for (size_t r = 0; r < order.size(); ++r) {
    rank[static_cast<size_t>(order[r])] = static_cast<int>(r);
    out.centres.col(static_cast<Eigen::Index>(r)) = centres[static_cast<size_t>(order[r])];
    out.counts.push_back(count[static_cast<size_t>(order[r])]);
  }
  for (Eigen::Index i = 0; i < n; ++i) out.assignment[static_cast<size_t>(i)] = rank[static_cast<size_t>(assign[static_cast<size_t>(i)])];
  return out;
}

double share_near(const Points& pts, const Points& refs, double radius) {
  if (pts.cols() == 0) return 0.0;
  if (refs.cols() == 0) return 0.0;
  if (pts.rows() != refs.rows()) throw std::invalid_argument("share_near: points of different dimensions");
  // Share of points whose nearest reference is within radius.
  const std::vector<double> d = nearest(pts, refs);
  const auto near = std::count_if(d.begin(), d.end(), [&](double v) { return v <= radius; });
  return static_cast<double>(near) / static_cast<double>(d.size());
}

}  // namespace situated::tools::attractor_eval
