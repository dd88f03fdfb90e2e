#pragma once
// The number types of the forward-kinematics pass (fk_pass.hpp; private).
//
// The pass is written once over a number type N, one value per pose:
//   * N = double: one pose. A 3-vector is one vec4 {x, y, z, 0}, so rotating two
//     columns of a frame, the product with K and an end point are a few vector
//     operations in registers (SIMD along x, y, z). A scalar pass that goes
//     through memory between rotations runs into store-forwarding stalls and
//     takes up to twice as long.
//   * N = a GCC vector of W doubles: W poses side by side (SIMD across poses),
//     a 3-vector is three such vectors (Vec3<N>).
// Every product-and-sum is an explicit fused multiply-add (fmadd below) with the
// same operands in the same order for every N, so a pose's joints are the same
// bits whichever number type, lane or batch computes them.
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "sincos.hpp"

#if defined(__FMA__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace posegeo::detail::lanes {

// Without AVX, GCC notes that passing a vector by value has another ABI; every
// function here taking or returning one is inlined, so no call ever does. (The
// note comes where templates are instantiated, at the end of the including file,
// so it stays off for the rest of that file: private kinematics sources.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#define POSEGEO_LANE_INLINE [[gnu::always_inline]] inline

// The single pose's 3-vector, {x, y, z, 0}. The pass's arrays live in double
// scratch memory and are read back as doubles: GCC lets a vector type alias
// its element type (it reloads a double after a vector store to the same place).
// No may_alias: GCC drops it, with a warning, where the type is a template argument.
typedef double vec4 __attribute__((vector_size(32)));

POSEGEO_LANE_INLINE vec4 vsplat(double x) { return vec4{x, x, x, x}; }

// a·b + c per element, fused exactly when the scalar madd is (sincos.hpp).
// (std::fma where no vector form exists: the same bits, only slower.)
POSEGEO_LANE_INLINE double fmadd(double a, double b, double c) { return madd(a, b, c); }
template <class V>
POSEGEO_LANE_INLINE V fmadd(V a, V b, V c) {
#if defined(__FMA__)
  constexpr std::size_t n = sizeof(V) / sizeof(double);
  V r;
#if defined(__AVX512F__)
  if constexpr (n % 8 == 0) {
    for (std::size_t i = 0; i < n; i += 8) {
      __m512d x, y, z;
      std::memcpy(&x, reinterpret_cast<const double*>(&a) + i, 64);
      std::memcpy(&y, reinterpret_cast<const double*>(&b) + i, 64);
      std::memcpy(&z, reinterpret_cast<const double*>(&c) + i, 64);
      const __m512d f = _mm512_fmadd_pd(x, y, z);
      std::memcpy(reinterpret_cast<double*>(&r) + i, &f, 64);
    }
    return r;
  }
#endif
  if constexpr (n % 4 == 0) {
    for (std::size_t i = 0; i < n; i += 4) {
      __m256d x, y, z;
      std::memcpy(&x, reinterpret_cast<const double*>(&a) + i, 32);
      std::memcpy(&y, reinterpret_cast<const double*>(&b) + i, 32);
      std::memcpy(&z, reinterpret_cast<const double*>(&c) + i, 32);
      const __m256d f = _mm256_fmadd_pd(x, y, z);
      std::memcpy(reinterpret_cast<double*>(&r) + i, &f, 32);
    }
    return r;
  } else {
    for (std::size_t l = 0; l < n; ++l) r[l] = std::fma(a[l], b[l], c[l]);
    return r;
  }
#else
  return a * b + c;
#endif
}

// A constant as N. x − 0 is x exactly (−0 included), so the compiler drops the
// subtraction and broadcasts x from memory into the operation that uses it;
// N{} + x would be an addition it must keep (it turns −0 into +0), and
// setting the lanes one by one compiles to one masked broadcast per lane.
template <class N>
POSEGEO_LANE_INLINE N splat(double x) {
  if constexpr (std::is_same_v<N, double>) {
    return x;
  } else {
    return x - N{};
  }
}

// W poses' 3-vector: one N per coordinate (the memory layout [xyz][lane]).
template <class N>
struct Vec3 {
  N r[3];
};

// The 3-vector type of N, and its size in doubles in memory.
template <class N>
using Col = std::conditional_t<std::is_same_v<N, double>, vec4, Vec3<N>>;

// A constant 3-vector.
template <class N>
POSEGEO_LANE_INLINE Col<N> col_const(const double* v) {
  if constexpr (std::is_same_v<N, double>) {
    return vec4{v[0], v[1], v[2], 0.0};
  } else {
    return Vec3<N>{{splat<N>(v[0]), splat<N>(v[1]), splat<N>(v[2])}};
  }
}

// a·s + b.
POSEGEO_LANE_INLINE vec4 col_fma(vec4 a, double s, vec4 b) {
#ifdef __FMA__
  return reinterpret_cast<vec4>(_mm256_fmadd_pd(reinterpret_cast<__m256d>(a), reinterpret_cast<__m256d>(vsplat(s)),
                                                  reinterpret_cast<__m256d>(b)));
#else
  return a * vsplat(s) + b;
#endif
}
template <class N>
POSEGEO_LANE_INLINE Vec3<N> col_fma(const Vec3<N>& a, N s, const Vec3<N>& b) {
  return {{fmadd(a.r[0], s, b.r[0]), fmadd(a.r[1], s, b.r[1]), fmadd(a.r[2], s, b.r[2])}};
}

// a·s.
POSEGEO_LANE_INLINE vec4 col_mul(vec4 a, double s) { return a * vsplat(s); }
template <class N>
POSEGEO_LANE_INLINE Vec3<N> col_mul(const Vec3<N>& a, N s) {
  return {{a.r[0] * s, a.r[1] * s, a.r[2] * s}};
}

POSEGEO_LANE_INLINE vec4 col_neg(vec4 a) { return -a; }
template <class N>
POSEGEO_LANE_INLINE Vec3<N> col_neg(const Vec3<N>& a) {
  return {{-a.r[0], -a.r[1], -a.r[2]}};
}

POSEGEO_LANE_INLINE vec4 col_add(vec4 a, vec4 b) { return a + b; }
template <class N>
POSEGEO_LANE_INLINE Vec3<N> col_add(const Vec3<N>& a, const Vec3<N>& b) {
  return {{a.r[0] + b.r[0], a.r[1] + b.r[1], a.r[2] + b.r[2]}};
}

// Coordinate r.
POSEGEO_LANE_INLINE double col_get(vec4 a, int r) { return a[r]; }
template <class N>
POSEGEO_LANE_INLINE N col_get(const Vec3<N>& a, int r) {
  return a.r[r];
}

}  // namespace posegeo::detail::lanes
