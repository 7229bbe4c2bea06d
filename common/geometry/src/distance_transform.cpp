#include "situated/geometry/distance_transform.hpp"

#include <limits>
#include <stdexcept>

namespace situated::geometry {
namespace {

// Stand-in for "no site": large enough to lose every comparison, small enough that squaring
// differences of indices added to it stays finite.
constexpr double kFar = 1e20;

// 1-D squared distance transform of a sampled function f (Felzenszwalb-Huttenlocher): the lower
// envelope of the parabolas (q - p)^2 + f(p). v, z and d are scratch of size n, n + 1, n.
void transform_1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    // Intersection of the parabola from q with the rightmost kept one; drop hidden parabolas.
    const double fq = f[q] + static_cast<double>(q) * q;
    double s = 0.0;
    while (true) {
      const int p = v[k];
      s = (fq - (f[p] + static_cast<double>(p) * p)) / (2.0 * static_cast<double>(q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    // Evaluate the envelope: the parabola whose interval holds q.
    while (z[k + 1] < static_cast<double>(q)) ++k;
    const double dq = static_cast<double>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<double> squared_distance_transform(const std::vector<std::uint8_t>& sites, int width,
                                               int height) {
  if (width <= 0 || height <= 0 ||
      sites.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("squared_distance_transform: size does not match the image");
  }
  const std::size_t w = static_cast<std::size_t>(width);
  const std::size_t h = static_cast<std::size_t>(height);
  const int n_max = width > height ? width : height;
  std::vector<double> out(w * h);
  std::vector<double> f(static_cast<std::size_t>(n_max));
  std::vector<double> d(static_cast<std::size_t>(n_max));
  std::vector<int> v(static_cast<std::size_t>(n_max));
  std::vector<double> z(static_cast<std::size_t>(n_max) + 1);

  // Columns: 1-D transform of 0 (site) / far along each column.
  for (std::size_t x = 0; x < w; ++x) {
    for (std::size_t y = 0; y < h; ++y) f[y] = sites[y * w + x] != 0 ? 0.0 : kFar;
    transform_1d(f.data(), height, d.data(), v.data(), z.data());
    for (std::size_t y = 0; y < h; ++y) out[y * w + x] = d[y];
  }
  // Rows: 1-D transform of the column result gives the 2-D squared distance.
  for (std::size_t y = 0; y < h; ++y) {
    for (std::size_t x = 0; x < w; ++x) f[x] = out[y * w + x];
    transform_1d(f.data(), width, d.data(), v.data(), z.data());
    for (std::size_t x = 0; x < w; ++x) {
      out[y * w + x] = d[x] >= kFar * 0.5 ? std::numeric_limits<double>::infinity() : d[x];
    }
  }
  return out;
}

}  // namespace situated::geometry
