#include "posegeo/stats/mann_whitney.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace posegeo {
namespace {

// P(U ≥ u) for the exact null distribution of U with sample sizes m ≤ n (no ties): by symmetry
// it is P(U ≤ m·n − u). The counts f(k) = #{rank sets with U = k} are the coefficients of the
// Gaussian binomial [m+n choose m]_q = Π_{i=1..m} (1 − q^{n+i}) / (1 − q^i), built factor by
// factor (each partial product is itself a Gaussian binomial: integer, non-negative), kept to
// degree K = m·n − u only. O(m·K) in long double (exact integers below 2^64).
double exact_upper_tail(long long u, long long m, long long n) {
  const long long K = m * n - u;
  if (K < 0) return 0.0;
  std::vector<long double> c(static_cast<std::size_t>(K + 1), 0.0L);
  c[0] = 1.0L;
  long double binom = 1.0L;
  for (long long i = 1; i <= m; ++i) {
    for (long long k = K; k >= n + i; --k) c[k] -= c[k - n - i];  // × (1 − q^{n+i})
    for (long long k = i; k <= K; ++k) c[k] += c[k - i];          // ÷ (1 − q^i)
    binom = binom * static_cast<long double>(n + i) / static_cast<long double>(i);
  }
  long double cdf = 0.0L;
  for (long double x : c) cdf += x;
  return static_cast<double>(cdf / binom);
}

}  // namespace

MannWhitneyResult mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty())
    throw std::invalid_argument("mann_whitney_u: both samples must be non-empty");
  const std::size_t n1 = x.size(), n2 = y.size(), N = n1 + n2;
  std::vector<double> xy(x);
  xy.insert(xy.end(), y.begin(), y.end());
  for (double v : xy)
    if (std::isnan(v)) throw std::invalid_argument("mann_whitney_u: NaN in a sample");

  // Average ranks (scipy.stats.rankdata "average"), and the tie term Σ(t³ − t).
  std::vector<std::size_t> order(N);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return xy[a] < xy[b]; });
  double rank_sum_x = 0.0, tie_term = 0.0;
  bool ties = false;
  for (std::size_t i = 0; i < N;) {
    std::size_t j = i + 1;
    while (j < N && xy[order[j]] == xy[order[i]]) ++j;
    const double t = static_cast<double>(j - i);
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1..j
    for (std::size_t k = i; k < j; ++k)
      if (order[k] < n1) rank_sum_x += rank;
    if (j - i > 1) {
      ties = true;
      tie_term += t * t * t - t;
    }
    i = j;
  }
  const double m1 = static_cast<double>(n1), m2 = static_cast<double>(n2);
  const double nn = static_cast<double>(N);

  MannWhitneyResult r{};
  r.u = rank_sum_x - m1 * (m1 + 1) / 2;
  const double u2 = m1 * m2 - r.u;
  const double u_big = std::max(r.u, u2);
  const double mu = m1 * m2 / 2;

  // Normal approximation (scipy _get_mwu_z): the numerator of U_big is U_big − μ − ½.
  const double sigma = std::sqrt(m1 * m2 / 12 * ((nn + 1) - tie_term / (nn * (nn - 1))));
  const double z_abs = sigma > 0 ? (u_big - mu - 0.5) / sigma : 0.0;
  r.z = (r.u == mu || !(sigma > 0)) ? 0.0 : (r.u > mu ? z_abs : -z_abs);

  // scipy 1.10 _mwu_choose_method: asymptotic if both sizes > 8, or if there are ties.
  r.exact = !(n1 > 8 && n2 > 8) && !ties;
  double p;
  if (r.exact) {
    const auto m = static_cast<long long>(std::min(n1, n2));
    const auto n = static_cast<long long>(std::max(n1, n2));
    p = 2.0 * exact_upper_tail(static_cast<long long>(std::llround(u_big)), m, n);
  } else if (!(sigma > 0)) {
    p = 1.0;  // every value tied: scipy's z is −inf, p clipped to 1
  } else {
    p = std::erfc(z_abs / std::sqrt(2.0));  // 2·Q(z), Q(z) = ½·erfc(z/√2)
  }
  r.p = std::clamp(p, 0.0, 1.0);
  return r;
}

}  // namespace posegeo
