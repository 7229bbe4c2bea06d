#pragma once
// The measurements of `situated experiment attractor`, free of DDS: how far apart two point sets
// are (mean nearest-neighbour distance and Hausdorff distance), the scale of a set, the
// correlation dimension of Grassberger and Procaccia, leader clustering, and how many points of
// a set lie near another. A point set is a D x N matrix, one point per column (as the RNN's
// rollouts hold their contexts).
#include <Eigen/Core>

#include <vector>

namespace situated::tools::attractor_eval {

using Points = Eigen::Ref<const Eigen::MatrixXd>;

// Root mean square distance of the points from their centroid (0 for fewer than two points).
double rms_radius(const Points& pts);

struct SetDistance {
  double mean_nn_ab = 0.0;  // mean over a in A of the distance to the nearest b in B
  double mean_nn_ba = 0.0;  // the same from B to A
  double mean_nn = 0.0;     // symmetric: the mean of the two
  double hausdorff = 0.0;   // max of the largest nearest-neighbour distances both ways
};
// Throws std::invalid_argument when a set is empty or the dimensions differ.
SetDistance set_distance(const Points& a, const Points& b);

// Mean over columns n of |a_n - b_n| (two orbits compared at the same time step); throws
// std::invalid_argument for different shapes or no columns.
double pointwise_distance(const Points& a, const Points& b);

struct CorrelationConfig {
  double q_lo = 0.002;     // the fit starts at the radius below which this share of pairs lies
  double q_hi = 0.05;      // and ends at the radius of this share (small r: inside the clusters of a
                           // clustered set, clear of saturation)
  int radii = 12;          // radii of the fit, log-spaced from r_lo to r_hi
  int max_points = 2000;   // a larger set is thinned evenly to this many points
  double zero = 1e-12;     // distances at or below this count as coincident points
};
CorrelationConfig correlation_config_defaults();

struct CorrelationDimension {
  double dimension = 0.0;  // least-squares slope of log C(r) against log r over [r_lo, r_hi]
  double r_lo = 0.0;       // fitted range (units of the points)
  double r_hi = 0.0;
  double fit_r2 = 0.0;     // coefficient of determination of the fit (1 when C is constant)
  int points = 0;          // points used
  double coincident_pairs = 0.0;  // share of pairs at distance <= zero (a finite set: large)
  std::vector<double> r, c;       // the correlation integral C(r) at the fitted radii
};
// Throws std::invalid_argument for fewer than 3 points or a bad config. A set whose pairs at the
// q_hi share coincide (a fixed point, a periodic orbit) has dimension 0.
CorrelationDimension correlation_dimension(const Points& pts, const CorrelationConfig& cfg = correlation_config_defaults());

struct Clusters {
  Eigen::MatrixXd centres;      // D x K
  std::vector<int> assignment;  // per point, its cluster
  std::vector<int> counts;      // per cluster, its points
};
// Leader clustering with radius `radius` (a point farther than radius from every centre opens a
// new cluster), then each point reassigned to the nearest centre and centres recomputed until
// nothing changes (at most `rounds` times). Clusters sorted by count, largest first.
Clusters leader_clusters(const Points& pts, double radius, int rounds = 20);

// Share of the columns of pts within `radius` of some column of refs (0 when pts is empty).
double share_near(const Points& pts, const Points& refs, double radius);

}  // namespace situated::tools::attractor_eval
