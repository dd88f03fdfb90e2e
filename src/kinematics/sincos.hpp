#pragma once
// Vectorisable sin and cos of many angles at once (private to kinematics).
//
// glibc's sin/cos cost ~8 ns each and do not vectorise; FK needs one pair per dof.
// Here: Cody–Waite reduction by π/2 (three parts, the first two 33 bits long, so
// n·part is exact for |n| < 2^20) and fdlibm's minimax kernels on [-π/4, π/4]
// (error < 1 ulp), written branch-free so the compiler turns the loop into SIMD.
// Angles beyond kMaxFast go through std::sin/std::cos instead.
// Every element is computed by the same expression whatever n, which keeps
// single-pose and batch results bit-identical.
#include <bit>
#include <cmath>
#include <cstdint>

namespace posegeo::detail {

// a·b + c, fused where the hardware has it (the results then differ from the
// unfused build by rounding only).
inline double madd(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

inline constexpr double kMaxFast = 1e5;  // |n| ≤ 2^17 ≪ 2^20

// One element; always inlined into the loop below.
[[gnu::always_inline]] inline void sincos_fast(double x, double& s_out, double& c_out) {
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;   // first 33 bits of π/2
  constexpr double pio2_2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double pio2_3 = 2.02226624879595063154e-21;   // π/2 − pio2_1 − pio2_2
  constexpr double shifter = 0x1.8p52;                     // adds with rounding to an integer

  const double t = x * two_over_pi + shifter;  // round(x·2/π) in the low mantissa bits
  const double n = t - shifter;
  const std::uint64_t q = std::bit_cast<std::uint64_t>(t);  // low 2 bits: n mod 4
  const double r = ((x - n * pio2_1) - n * pio2_2) - n * pio2_3;  // |r| ≤ π/4 (+ε)
  const double z = r * r;

  // fdlibm __kernel_sin(r, 0, 0).
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double ps = madd(z, madd(z, madd(z, madd(z, S6, S5), S4), S3), S2);
  const double sr = madd(z * r, madd(z, ps, S1), r);

  // FreeBSD __kernel_cos(r, 0): w + (((1 − w) − hz) + z·pc), the bracket recovers
  // the rounding error of w = 1 − z/2.
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double pc = z * madd(z, madd(z, madd(z, madd(z, madd(z, C6, C5), C4), C3), C2), C1);
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double cr = w + (((1.0 - w) - hz) + z * pc);

  // Quadrant: sin x = (s, c, −s, −c)[q], cos x = (c, −s, −c, s)[q]; as bit operations.
  const std::uint64_t swap = 0 - (q & 1);  // all ones in odd quadrants
  const std::uint64_t sb = std::bit_cast<std::uint64_t>(sr), cb = std::bit_cast<std::uint64_t>(cr);
  const std::uint64_t s_sel = (sb & ~swap) | (cb & swap);
  const std::uint64_t c_sel = (cb & ~swap) | (sb & swap);
  s_out = std::bit_cast<double>(s_sel ^ ((q & 2) << 62));
  c_out = std::bit_cast<double>(c_sel ^ (((q + 1) & 2) << 62));
}

// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n. The arrays must not overlap.
inline void sincos_array(const double* __restrict x, double* __restrict s, double* __restrict c,
                         int n) {
  // NaN and ±inf already come out NaN; only large finite angles need the slow path.
  // The check compares |x|'s bits; without 64-bit vector compares (SSE4.2) it
  // goes in a loop of its own, lest it keep the main loop from vectorising.
  constexpr std::uint64_t abs_mask = ~(std::uint64_t{1} << 63);
  constexpr std::uint64_t max_bits = std::bit_cast<std::uint64_t>(kMaxFast);
  std::uint64_t slow = 0;
#ifdef __SSE4_2__
  for (int i = 0; i < n; ++i) {
    sincos_fast(x[i], s[i], c[i]);
    slow |= (std::bit_cast<std::uint64_t>(x[i]) & abs_mask) > max_bits;
  }
#else
  for (int i = 0; i < n; ++i) sincos_fast(x[i], s[i], c[i]);
  for (int i = 0; i < n; ++i) slow |= (std::bit_cast<std::uint64_t>(x[i]) & abs_mask) > max_bits;
#endif
  if (slow) [[unlikely]] {
    for (int i = 0; i < n; ++i)
      if (std::abs(x[i]) > kMaxFast) {
        s[i] = std::sin(x[i]);
        c[i] = std::cos(x[i]);
      }
  }
}

}  // namespace posegeo::detail
