// Euclidean distance matrices between rows (angle and position measures).
//
// d(x, y) = sqrt(Σ_k (x_k − y_k)²) from direct differences, never from
// ‖x‖² + ‖y‖² − 2x·y (which cancels catastrophically for close rows and does
// not give exact zeros). Layout: the output-row set is transposed to [k][row]
// so eight consecutive rows fill one vector; the output-column set stays
// row-major and is broadcast. A register-blocked micro-kernel computes a
// 24-row × 4-column block (12 accumulators), inside square tiles of 96 × 96
// (panels stay in L1/L2); tiles are the parallel tasks. Columns that are the
// same in every row contribute exact zeros and are dropped (e.g. the root and
// the dof-less hip joints of F), which leaves the sums unchanged bit for bit.
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "pairwise_kernels.hpp"
#include "pairwise_simd.hpp"
#include "pairwise_tiles.hpp"

namespace posegeo::detail {
namespace {

using namespace simd;

constexpr int kR = 4;           // broadcast rows (output columns) per micro-block
constexpr int kV = 3;           // vectors of lanes (output rows) per micro-block
constexpr int kLanes = kV * W;  // 24
constexpr int kTile = 96;       // tile edge, a multiple of kR and kLanes
static_assert(kTile % kR == 0 && kTile % kLanes == 0);

// Columns not constant over the rows of a (and b).
std::vector<int> varying_columns(const RowMatrixXd& a, const RowMatrixXd* b) {
  std::vector<int> keep;
  const RowMatrixXd& first = a.rows() > 0 ? a : *b;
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
  int dims = 0;
  std::ptrdiff_t lanes_ld = 0;      // padded row count of the lane table
  std::vector<double> lanes;        // [k][row], zero padded
  std::vector<double> bcast;        // [row][k], zero padded to a multiple of kR rows
};

// acc[i][v] = Σ_k (L[k][8v + lane] − B[i][k])² for the block at L, B.
[[gnu::noinline]] void micro_kernel(const double* __restrict L, std::ptrdiff_t ldL, const double* __restrict B,
                                    int dims, vd (&acc)[kR][kV]) {
  for (int i = 0; i < kR; ++i)
    for (int v = 0; v < kV; ++v) acc[i][v] = splat(0.0);
  for (int k = 0; k < dims; ++k) {
    vd y[kV];
    for (int v = 0; v < kV; ++v) y[v] = load(L + k * ldL + v * W);
    for (int i = 0; i < kR; ++i) {
      const double x = B[i * dims + k];
      for (int v = 0; v < kV; ++v) {
        const vd d = y[v] - x;
        acc[i][v] = d * d + acc[i][v];
      }
    }
  }
  for (int i = 0; i < kR; ++i)
    for (int v = 0; v < kV; ++v) acc[i][v] = vsqrt(acc[i][v]);
}

// One tile: output rows [r0, r1) × columns [c0, c1). Returns the pairs stored.
std::size_t tile(const Tables& t, const Shape& sh, std::ptrdiff_t r0, std::ptrdiff_t r1, std::ptrdiff_t c0,
                 std::ptrdiff_t c1) {
  std::size_t pairs = 0;
  vd acc[kR][kV];
  for (std::ptrdiff_t cb = c0; cb < c1; cb += kR) {
    for (std::ptrdiff_t rb = r0; rb < r1; rb += kLanes) {
      if (sh.symmetric && rb >= cb + kR - 1) break;  // the block holds no r < c
      micro_kernel(t.lanes.data() + rb, t.lanes_ld, t.bcast.data() + cb * t.dims, t.dims, acc);
      for (int i = 0; i < kR; ++i) pairs += store_lanes<kV>(sh, rb, cb + i, acc[i]);
    }
  }
  return pairs;
}

}  // namespace

void euclidean_distances(const RowMatrixXd& a, const RowMatrixXd* b, const KernelRun& run) {
  const RowMatrixXd& cset = b ? *b : a;
  const Shape sh{a.rows(), cset.rows(), b == nullptr, run.out};
  if (sh.rows == 0 || sh.cols == 0) return;

  Tables t;
  const std::vector<int> keep = varying_columns(a, b);
  t.dims = static_cast<int>(keep.size());
  t.lanes_ld = round_up(sh.rows, kTile);
  t.lanes.assign(std::max<std::size_t>(1, static_cast<std::size_t>(t.dims) * t.lanes_ld), 0.0);
  for (int k = 0; k < t.dims; ++k)
    for (std::ptrdiff_t r = 0; r < sh.rows; ++r) t.lanes[k * t.lanes_ld + r] = a(r, keep[k]);
  const std::ptrdiff_t cols_pad = round_up(sh.cols, kTile);
  t.bcast.assign(std::max<std::size_t>(1, static_cast<std::size_t>(cols_pad) * t.dims), 0.0);
  for (std::ptrdiff_t c = 0; c < sh.cols; ++c)
    for (int k = 0; k < t.dims; ++k) t.bcast[c * t.dims + k] = cset(c, keep[k]);

  const auto tiles = tile_list(sh, kTile);
  zero_diagonal(sh);
  run_tasks(
      tiles.size(), total_pairs(sh), run.threads, run.progress, [] { return 0; },
      [&](std::size_t task, int) {
        const auto [i, j] = tiles[task];
        return tile(t, sh, i * kTile, (i + 1) * kTile, j * kTile, (j + 1) * kTile);
      });
}

}  // namespace posegeo::detail
