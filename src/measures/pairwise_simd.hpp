#pragma once
// The float64 lanes of the pairwise kernels (private to src/measures).
//
// GCC/Clang vector extensions: portable C++, no intrinsics needed. One vector
// is one register of the widest kind the target has: 8 lanes with AVX-512
// (-march=native here), 4 with AVX, 2 with SSE2 (POSEGEO_NATIVE=OFF) or
// elsewhere. Every operation is lane-wise, so a lane's result never depends on
// what the other lanes hold: a pair's distance is the same bits whichever lane,
// group or thread computes it. a·b + c is written as such; the compiler fuses
// it where the target has FMA (GCC's default -ffp-contract=fast for C++).
#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__AVX512F__) || defined(__AVX__) || defined(__SSE2__)
#include <immintrin.h>
#endif

#if defined(__AVX512F__)
#define POSEGEO_LANES 8
#elif defined(__AVX__)
#define POSEGEO_LANES 4
#else
#define POSEGEO_LANES 2
#endif

namespace posegeo::detail::simd {

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // vectors wider than the target's: ABI note only
#endif

inline constexpr int W = POSEGEO_LANES;  // lanes
typedef double vd __attribute__((vector_size(8 * POSEGEO_LANES)));
typedef std::int64_t vi __attribute__((vector_size(8 * POSEGEO_LANES)));  // masks: all ones / zeros per lane

#define POSEGEO_INLINE [[gnu::always_inline]] inline

POSEGEO_INLINE vd splat(double x) { return vd{} + x; }
POSEGEO_INLINE vd load(const double* p) {
  vd v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
POSEGEO_INLINE void store(double* p, vd v) { std::memcpy(p, &v, sizeof v); }
POSEGEO_INLINE vd select(vi mask, vd yes, vd no) {
  return reinterpret_cast<vd>((reinterpret_cast<vi>(yes) & mask) | (reinterpret_cast<vi>(no) & ~mask));
}

// √x per lane (x ≥ 0). The generic loop keeps errno handling and stays scalar,
// hence the x86 forms.
POSEGEO_INLINE vd vsqrt(vd x) {
#if POSEGEO_LANES == 8 && defined(__AVX512F__)
  // (the masked form: GCC 12 warns about _mm512_sqrt_pd's undefined source)
  const __m512d m = reinterpret_cast<__m512d>(x);
  return reinterpret_cast<vd>(_mm512_mask_sqrt_pd(m, 0xFF, m));
#elif POSEGEO_LANES == 4 && defined(__AVX__)
  return reinterpret_cast<vd>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x)));
#elif POSEGEO_LANES == 2 && defined(__SSE2__)
  return reinterpret_cast<vd>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x)));
#else
  vd r;
  for (int l = 0; l < W; ++l) r[l] = std::sqrt(x[l]);
  return r;
#endif
}

inline constexpr double kMaxFastAngle = 1e5;  // beyond: std::sin/std::cos (see vsincos)

// True when any lane of the mask is set.
POSEGEO_INLINE bool any(vi mask) {
  std::int64_t lanes[W];
  std::memcpy(lanes, &mask, sizeof mask);
  std::int64_t r = 0;
  for (int l = 0; l < W; ++l) r |= lanes[l];
  return r != 0;
}

// Lanes that vsincos_fast does not cover: |x| > kMaxFastAngle or not finite.
POSEGEO_INLINE vi sincos_slow_lanes(vd x) {
  constexpr std::int64_t max_bits = 0x40F86A0000000000;  // the bits of 1e5
  static_assert(kMaxFastAngle == 1e5);
  return (reinterpret_cast<vi>(x) & INT64_MAX) > max_bits;  // |x| as bits; NaN and inf compare above
}

// s = sin x, c = cos x per lane for |x| ≤ kMaxFastAngle, < 1 ulp: Cody–Waite
// reduction by π/2 (three parts of 33 bits, so n·part is exact for |n| < 2^20)
// and fdlibm's minimax kernels on [−π/4, π/4].
POSEGEO_INLINE void vsincos_fast(vd x, vd& s_out, vd& c_out) {
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;
  constexpr double pio2_2 = 6.07710050630396597660e-11;
  constexpr double pio2_3 = 2.02226624879595063154e-21;
  constexpr double shifter = 0x1.8p52;
  const vd t = x * two_over_pi + shifter;  // round(x·2/π) in the low mantissa bits
  const vd n = t - shifter;
  const vi q = reinterpret_cast<vi>(t);
  const vd r = ((x - n * pio2_1) - n * pio2_2) - n * pio2_3;
  const vd z = r * r;

  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const vd ps = z * (z * (z * (z * S6 + S5) + S4) + S3) + S2;
  const vd sr = (z * r) * (z * ps + S1) + r;

  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const vd pc = z * (z * (z * (z * (z * (z * C6 + C5) + C4) + C3) + C2) + C1);
  const vd hz = 0.5 * z;
  const vd w = 1.0 - hz;
  const vd cr = w + (((1.0 - w) - hz) + z * pc);

  // sin x = (s, c, −s, −c)[q mod 4], cos x = (c, −s, −c, s)[q mod 4].
  const vi odd = -(q & 1);
  const vd s_sel = select(odd, cr, sr), c_sel = select(odd, sr, cr);
  s_out = reinterpret_cast<vd>(reinterpret_cast<vi>(s_sel) ^ ((q & 2) << 62));
  c_out = reinterpret_cast<vd>(reinterpret_cast<vi>(c_sel) ^ (((q + 1) & 2) << 62));
}

// Lanes in `slow` get std::sin/std::cos.
inline void sincos_fix(vd x, vi slow, vd& s_out, vd& c_out) {
  for (int l = 0; l < W; ++l)
    if (slow[l]) {
      s_out[l] = std::sin(x[l]);
      c_out[l] = std::cos(x[l]);
    }
}

// Any finite x: vsincos_fast, lanes beyond its range by std::sin/std::cos.
POSEGEO_INLINE void vsincos(vd x, vd& s_out, vd& c_out) {
  vsincos_fast(x, s_out, c_out);
  const vi slow = sincos_slow_lanes(x);
  if (any(slow)) [[unlikely]]
    sincos_fix(x, slow, s_out, c_out);
}

// atan2(√y2, √x2) for y2, x2 ≥ 0, not both 0 (result in [0, π/2], ~1 ulp).
// fdlibm's atan on [0, 1] (three of its ranges), the octant above π/4 by
// π/2 − atan(x/y).
POSEGEO_INLINE vd vatan2_sq(vd y2, vd x2) {
  const vi upper = y2 > x2;
  const vd t = vsqrt(select(upper, x2, y2) / select(upper, y2, x2));  // ∈ [0, 1]
  // Ranges [0, 7/16), [7/16, 11/16), [11/16, 1]: atan t = hi + atan(x).
  const vi mid = t >= 0.4375, high = t >= 0.6875;
  const vd x = select(high, (t - 1.0) / (t + 1.0), select(mid, (2.0 * t - 1.0) / (2.0 + t), t));
  constexpr double atan_half_hi = 4.63647609000806093515e-01, atan_half_lo = 2.26987774529616870924e-17;
  constexpr double atan_one_hi = 7.85398163397448278999e-01, atan_one_lo = 3.06161699786838301793e-17;
  const vd hi = select(high, splat(atan_one_hi), select(mid, splat(atan_half_hi), splat(0.0)));
  const vd lo = select(high, splat(atan_one_lo), select(mid, splat(atan_half_lo), splat(0.0)));
  constexpr double aT0 = 3.33333333333329318027e-01, aT1 = -1.99999999998764832476e-01,
                   aT2 = 1.42857142725034663711e-01, aT3 = -1.11111104054623557880e-01,
                   aT4 = 9.09088713343650656196e-02, aT5 = -7.69187620504482999495e-02,
                   aT6 = 6.66107313738753120669e-02, aT7 = -5.83357013379057348645e-02,
                   aT8 = 4.97687799461593236017e-02, aT9 = -3.65315727442169155270e-02,
                   aT10 = 1.62858201153657823623e-02;
  const vd z = x * x;
  const vd w = z * z;
  const vd s1 = z * (w * (w * (w * (w * (w * aT10 + aT8) + aT6) + aT4) + aT2) + aT0);
  const vd s2 = w * (w * (w * (w * (w * aT9 + aT7) + aT5) + aT3) + aT1);
  // atan t = hi − ((x·(s1 + s2) − lo) − x); above π/4: π/2 − atan t.
  const vd tail = (x * (s1 + s2) - lo) - x;
  constexpr double pio2_hi = 1.57079632679489655800e+00, pio2_lo = 6.12323399573676603587e-17;
  // π/2 − (hi − tail) = (π/2 − hi) + (tail + pio2_lo); π/2 − hi is exact for these hi.
  return select(upper, (pio2_hi - hi) + (tail + pio2_lo), hi - tail);
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace posegeo::detail::simd
