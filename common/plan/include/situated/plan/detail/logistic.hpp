// The logistic function y = 1 / (1 + e^-z) of the network's units, for the planner's cascade (not
// an API). Eigen's double logistic goes through its generic exp, which is slow with SSE2 only
// (about 2 us of the ~3.5 us of one 15-step forward pass of the 10-12-9 net); this one computes
// e^-z as 2^k e^r, |r| <= ln 2 / 2, with a degree-12 Taylor polynomial evaluated by Estrin's
// scheme (short dependency chains: the cascade is latency-bound), two doubles at a time with
// SSE2. Relative error below 1e-15 against std::exp; the scalar and SSE2 paths do the same
// operations in the same order and agree bit for bit. z is clamped to [-708, 708]
// (y = 3.3e-308 ... 1 - 1e-308 at the ends, i.e. 0 and 1 within double precision).
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace situated::plan::detail {

namespace logistic_constants {
inline constexpr double kLog2e = 1.4426950408889634;               // 1 / ln 2
inline constexpr double kLn2Hi = 6.93147180369123816490e-01;       // ln 2, high part
inline constexpr double kLn2Lo = 1.90821492927058770002e-10;       // ln 2 - kLn2Hi
inline constexpr double kMagic = 6755399441055744.0;               // 1.5 * 2^52: rounds to integer
inline constexpr double kClamp = 708.0;                            // e^708 < DBL_MAX
// 1 / i!, i = 0..12
inline constexpr double kC[13] = {1.0,
                                  1.0,
                                  1.0 / 2.0,
                                  1.0 / 6.0,
                                  1.0 / 24.0,
                                  1.0 / 120.0,
                                  1.0 / 720.0,
                                  1.0 / 5040.0,
                                  1.0 / 40320.0,
                                  1.0 / 362880.0,
                                  1.0 / 3628800.0,
                                  1.0 / 39916800.0,
                                  1.0 / 479001600.0};
}  // namespace logistic_constants

// One value.
inline double logistic_scalar(double x) {
  using namespace logistic_constants;
  const double z = std::min(std::max(-x, -kClamp), kClamp);
  // e^z = 2^k e^r, k = round(z / ln 2), r = z - k ln 2
  const double kd = z * kLog2e + kMagic;
  const std::uint64_t k = std::bit_cast<std::uint64_t>(kd) - std::bit_cast<std::uint64_t>(kMagic);
  const double kr = kd - kMagic;
  const double r = (z - kr * kLn2Hi) - kr * kLn2Lo;
  // e^r = sum_{i=0}^{12} r^i / i!, Estrin's scheme
  const double r2 = r * r;
  const double r4 = r2 * r2;
  const double r8 = r4 * r4;
  const double a0 = kC[0] + kC[1] * r;
  const double a1 = kC[2] + kC[3] * r;
  const double a2 = kC[4] + kC[5] * r;
  const double a3 = kC[6] + kC[7] * r;
  const double a4 = kC[8] + kC[9] * r;
  const double a5 = kC[10] + kC[11] * r;
  const double b0 = a0 + a1 * r2;
  const double b1 = a2 + a3 * r2;
  const double b2 = a4 + a5 * r2;
  const double d0 = b0 + b1 * r4;
  const double d1 = b2 + kC[12] * r4;
  const double p = d0 + d1 * r8;
  const double two_k = std::bit_cast<double>((k + 1023u) << 52);
  return 1.0 / (1.0 + p * two_k);
}

#if defined(__SSE2__)
// Two values, the same operations as logistic_scalar().
inline __m128d logistic_sse2(__m128d x) {
  using namespace logistic_constants;
  __m128d z = _mm_sub_pd(_mm_setzero_pd(), x);
  z = _mm_min_pd(_mm_max_pd(z, _mm_set1_pd(-kClamp)), _mm_set1_pd(kClamp));
  const __m128d magic = _mm_set1_pd(kMagic);
  const __m128d kd = _mm_add_pd(_mm_mul_pd(z, _mm_set1_pd(kLog2e)), magic);
  const __m128i k = _mm_sub_epi64(_mm_castpd_si128(kd), _mm_castpd_si128(magic));
  const __m128d kr = _mm_sub_pd(kd, magic);
  const __m128d r = _mm_sub_pd(_mm_sub_pd(z, _mm_mul_pd(kr, _mm_set1_pd(kLn2Hi))),
                               _mm_mul_pd(kr, _mm_set1_pd(kLn2Lo)));
  const __m128d r2 = _mm_mul_pd(r, r);
  const __m128d r4 = _mm_mul_pd(r2, r2);
  const __m128d r8 = _mm_mul_pd(r4, r4);
  const __m128d a0 = _mm_add_pd(_mm_set1_pd(kC[0]), _mm_mul_pd(_mm_set1_pd(kC[1]), r));
  const __m128d a1 = _mm_add_pd(_mm_set1_pd(kC[2]), _mm_mul_pd(_mm_set1_pd(kC[3]), r));
  const __m128d a2 = _mm_add_pd(_mm_set1_pd(kC[4]), _mm_mul_pd(_mm_set1_pd(kC[5]), r));
  const __m128d a3 = _mm_add_pd(_mm_set1_pd(kC[6]), _mm_mul_pd(_mm_set1_pd(kC[7]), r));
  const __m128d a4 = _mm_add_pd(_mm_set1_pd(kC[8]), _mm_mul_pd(_mm_set1_pd(kC[9]), r));
  const __m128d a5 = _mm_add_pd(_mm_set1_pd(kC[10]), _mm_mul_pd(_mm_set1_pd(kC[11]), r));
  const __m128d b0 = _mm_add_pd(a0, _mm_mul_pd(a1, r2));
  const __m128d b1 = _mm_add_pd(a2, _mm_mul_pd(a3, r2));
  const __m128d b2 = _mm_add_pd(a4, _mm_mul_pd(a5, r2));
  const __m128d d0 = _mm_add_pd(b0, _mm_mul_pd(b1, r4));
  const __m128d d1 = _mm_add_pd(b2, _mm_mul_pd(_mm_set1_pd(kC[12]), r4));
  const __m128d p = _mm_add_pd(d0, _mm_mul_pd(d1, r8));
  const __m128d two_k =
      _mm_castsi128_pd(_mm_slli_epi64(_mm_add_epi64(k, _mm_set1_epi64x(1023)), 52));
  const __m128d one = _mm_set1_pd(1.0);
  return _mm_div_pd(one, _mm_add_pd(one, _mm_mul_pd(p, two_k)));
}
#endif

// v[i] = logistic(v[i]) for i < n.
inline void logistic_inplace(double* v, long n) {
  long i = 0;
#if defined(__SSE2__)
  for (; i + 2 <= n; i += 2) _mm_storeu_pd(v + i, logistic_sse2(_mm_loadu_pd(v + i)));
#endif
  for (; i < n; ++i) v[i] = logistic_scalar(v[i]);
}

}  // namespace situated::plan::detail
