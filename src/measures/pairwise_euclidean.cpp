// Euclidean distance matrices between rows (angle and position measures).
//
// d(x, y) = sqrt(Σ_k (x_k − y_k)²) from direct differences, never from
// ‖x‖² + ‖y‖² − 2x·y (which cancels catastrophically for close rows and does
// not give exact zeros). Layout: the output-row set is packed once into panels
// of kLanes rows, [panel][k][row], so consecutive rows fill a vector and a
// micro-block reads one contiguous few-KiB panel (a [k][row] table would put
// every k on its own page); the output-column set is read in place and
// broadcast. A register-blocked micro-kernel computes kLanes output rows × 8
// output columns (with AVX-512: 16 × 8, 16 accumulators) inside square tiles of
// 96 × 96, which are the parallel tasks. Results go out as whole vectors: down
// the column-major matrix directly, and — symmetric case, AVX-512 — across,
// after an 8 × 8 in-register transpose, so the mirrored half is written in full
// cache lines too. Columns that are the same in every row contribute exact zeros and
// are skipped (the root and the dof-less hip joints of F, say), which leaves
// every sum unchanged bit for bit.
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "pairwise_kernels.hpp"
#include "pairwise_scratch.hpp"
#include "pairwise_simd.hpp"
#include "pairwise_tiles.hpp"

namespace posegeo::detail {
namespace {

using namespace simd;

constexpr int kR = 8;  // output columns per micro-block (broadcast rows)
// Vectors of output rows per micro-block: kR·kV accumulators must stay in
// registers (32 with AVX-512; a vector is 2 or 4 registers on narrower targets).
#if defined(__AVX512F__)
constexpr int kV = 2;
#else
constexpr int kV = 1;
#endif
constexpr int kLanes = kV * W;  // output rows per micro-block and panel
constexpr int kTile = 96;       // tile edge, a multiple of kR and kLanes
static_assert(kTile % kR == 0 && kTile % kLanes == 0);

// Columns not constant over the rows of a (and b).
std::vector<int> varying_columns(const Rows& a, const Rows* b) {
  std::vector<int> keep;
  const Rows& first = a.rows() > 0 ? a : *b;
  for (int k = 0; k < first.cols(); ++k) {
    const double v = first(0, k);
    bool varies = false;
    for (Eigen::Index i = 0; i < a.rows() && !varies; ++i) varies = a(i, k) != v;
    if (b)
      for (Eigen::Index i = 0; i < b->rows() && !varies; ++i) varies = (*b)(i, k) != v;
    if (varies) keep.push_back(k);
  }
  return keep;
}

struct Tables {
  std::vector<int> cols;      // the columns that count
  std::ptrdiff_t panels;      // panels of kLanes output rows
  ScratchBuffer lanes;        // [panel][k][kLanes], zero padded
  const double* bcast;        // output-column rows, in place
  std::ptrdiff_t bcast_stride, bcast_rows;
  Tables(std::vector<int> c, std::ptrdiff_t rows)
      : cols(std::move(c)),
        panels(round_up(rows, kTile) / kLanes),
        lanes(std::max<std::size_t>(1, cols.size() * panels * kLanes)) {}
  const double* panel(std::ptrdiff_t rb) const { return lanes.data() + (rb / kLanes) * cols.size() * kLanes; }
};

// out[i][v] = sqrt(Σ_k (L[k][8v + lane] − B_i[col_k])²) for one block. The sums
// are locals (registers): `out` could alias the inputs as far as the compiler
// knows, and storing it every k would make the loop store-bound.
[[gnu::noinline]] void micro_kernel(const double* __restrict L, std::ptrdiff_t ldL, const double* const (&B)[kR],
                                    const int* __restrict cols, int dims, vd (&out)[kR][kV]) {
  vd acc[kR][kV];
  for (int i = 0; i < kR; ++i)
    for (int v = 0; v < kV; ++v) acc[i][v] = splat(0.0);
  const double* b[kR];
  for (int i = 0; i < kR; ++i) b[i] = B[i];
  for (int k = 0; k < dims; ++k) {
    vd y[kV];
    for (int v = 0; v < kV; ++v) y[v] = load(L + k * ldL + v * W);
    const int col = cols[k];
    for (int i = 0; i < kR; ++i) {
      const double x = b[i][col];
      for (int v = 0; v < kV; ++v) {
        const vd d = y[v] - x;
        acc[i][v] = d * d + acc[i][v];
      }
    }
  }
  for (int i = 0; i < kR; ++i)
    for (int v = 0; v < kV; ++v) out[i][v] = vsqrt(acc[i][v]);
}

#if POSEGEO_LANES == 8
#define POSEGEO_SHUFFLE(a, b, ...) __builtin_shufflevector(a, b, __VA_ARGS__)
// r[i][j] → r[j][i] for an 8 × 8 block.
POSEGEO_INLINE void transpose8(vd (&r)[8]) {
  vd a[4], b[4];
  for (int p = 0; p < 4; ++p) {
    a[p] = POSEGEO_SHUFFLE(r[2 * p], r[2 * p + 1], 0, 8, 2, 10, 4, 12, 6, 14);
    b[p] = POSEGEO_SHUFFLE(r[2 * p], r[2 * p + 1], 1, 9, 3, 11, 5, 13, 7, 15);
  }
  const vd c0 = POSEGEO_SHUFFLE(a[0], a[1], 0, 1, 8, 9, 4, 5, 12, 13);
  const vd c2 = POSEGEO_SHUFFLE(a[0], a[1], 2, 3, 10, 11, 6, 7, 14, 15);
  const vd e0 = POSEGEO_SHUFFLE(a[2], a[3], 0, 1, 8, 9, 4, 5, 12, 13);
  const vd e2 = POSEGEO_SHUFFLE(a[2], a[3], 2, 3, 10, 11, 6, 7, 14, 15);
  const vd d1 = POSEGEO_SHUFFLE(b[0], b[1], 0, 1, 8, 9, 4, 5, 12, 13);
  const vd d3 = POSEGEO_SHUFFLE(b[0], b[1], 2, 3, 10, 11, 6, 7, 14, 15);
  const vd f1 = POSEGEO_SHUFFLE(b[2], b[3], 0, 1, 8, 9, 4, 5, 12, 13);
  const vd f3 = POSEGEO_SHUFFLE(b[2], b[3], 2, 3, 10, 11, 6, 7, 14, 15);
  r[0] = POSEGEO_SHUFFLE(c0, e0, 0, 1, 2, 3, 8, 9, 10, 11);
  r[4] = POSEGEO_SHUFFLE(c0, e0, 4, 5, 6, 7, 12, 13, 14, 15);
  r[2] = POSEGEO_SHUFFLE(c2, e2, 0, 1, 2, 3, 8, 9, 10, 11);
  r[6] = POSEGEO_SHUFFLE(c2, e2, 4, 5, 6, 7, 12, 13, 14, 15);
  r[1] = POSEGEO_SHUFFLE(d1, f1, 0, 1, 2, 3, 8, 9, 10, 11);
  r[5] = POSEGEO_SHUFFLE(d1, f1, 4, 5, 6, 7, 12, 13, 14, 15);
  r[3] = POSEGEO_SHUFFLE(d3, f3, 0, 1, 2, 3, 8, 9, 10, 11);
  r[7] = POSEGEO_SHUFFLE(d3, f3, 4, 5, 6, 7, 12, 13, 14, 15);
}
#undef POSEGEO_SHUFFLE
#endif

// Stores one block (rows rb…rb+15, columns cb…cb+7); returns the pairs stored.
std::size_t store_block(const Shape& sh, std::ptrdiff_t rb, std::ptrdiff_t cb, vd (&acc)[kR][kV]) {
  const bool full = rb + kLanes <= sh.rows && cb + kR <= sh.cols && (!sh.symmetric || rb + kLanes <= cb);
  if (!full) {
    std::size_t pairs = 0;
    for (int i = 0; i < kR; ++i) pairs += store_lanes<kV>(sh, rb, cb + i, acc[i]);
    return pairs;
  }
  for (int i = 0; i < kR; ++i)
    for (int v = 0; v < kV; ++v) store(&sh.out(rb + v * W, cb + i), acc[i][v]);
  if (sh.symmetric) {
#if POSEGEO_LANES == 8
    static_assert(kR == W);
    for (int v = 0; v < kV; ++v) {
      vd t[8];
      for (int i = 0; i < kR; ++i) t[i] = acc[i][v];
      transpose8(t);  // t[l] = the 8 columns of output row rb + 8v + l
      for (int l = 0; l < W; ++l) store(&sh.out(cb, rb + v * W + l), t[l]);
    }
#else
    for (int v = 0; v < kV; ++v)
      for (int l = 0; l < W; ++l)
        for (int i = 0; i < kR; ++i) sh.out(cb + i, rb + v * W + l) = acc[i][v][l];
#endif
  }
  return kLanes * kR;
}

// One tile: output rows [r0, r0 + kTile) × columns [c0, c0 + kTile).
std::size_t tile(const Tables& t, const Shape& sh, std::ptrdiff_t r0, std::ptrdiff_t c0) {
  std::size_t pairs = 0;
  vd acc[kR][kV];
  const std::ptrdiff_t r1 = std::min<std::ptrdiff_t>(r0 + kTile, sh.rows);
  const std::ptrdiff_t c1 = std::min<std::ptrdiff_t>(c0 + kTile, sh.cols);
  const int dims = static_cast<int>(t.cols.size());
  // Columns outer: the direct stores then run down eight columns in sequence.
  for (std::ptrdiff_t cb = c0; cb < c1; cb += kR) {
    const double* B[kR];
    for (int i = 0; i < kR; ++i)
      B[i] = t.bcast + std::min<std::ptrdiff_t>(cb + i, t.bcast_rows - 1) * t.bcast_stride;
    for (std::ptrdiff_t rb = r0; rb < r1; rb += kLanes) {
      if (sh.symmetric && rb >= cb + kR - 1) break;  // this and later blocks hold no r < c
      micro_kernel(t.panel(rb), kLanes, B, t.cols.data(), dims, acc);
      pairs += store_block(sh, rb, cb, acc);
    }
  }
  return pairs;
}

}  // namespace

void euclidean_distances(const Rows& a, const Rows* b, const KernelRun& run) {
  const Rows& cset = b ? *b : a;
  const Shape sh{a.rows(), cset.rows(), b == nullptr, run.out};
  if (sh.rows == 0 || sh.cols == 0) return;

  Tables t(varying_columns(a, b), sh.rows);
  const std::size_t dims = t.cols.size();
  for (std::ptrdiff_t p = 0; p < t.panels; ++p) {
    double* panel = t.lanes.data() + p * dims * kLanes;
    for (int l = 0; l < kLanes; ++l) {
      const std::ptrdiff_t r = p * kLanes + l;
      for (std::size_t k = 0; k < dims; ++k) panel[k * kLanes + l] = r < sh.rows ? a(r, t.cols[k]) : 0.0;
    }
  }
  t.bcast = cset.data();
  t.bcast_stride = cset.outerStride();
  t.bcast_rows = cset.rows();

  const auto tiles = tile_list(sh, kTile);
  zero_diagonal(sh);
  run_tasks(
      tiles.size(), total_pairs(sh), run.threads, run.progress, [] { return 0; },
      [&](std::size_t task, int) {
        const auto [i, j] = tiles[task];
        return tile(t, sh, i * kTile, j * kTile);
      });
}

}  // namespace posegeo::detail
