// geodesic matrices: one trust-region solve (geodesic.hpp) per pair.
//
// Solves take milliseconds and vary a lot, so every pair is its own task
// (dynamic). Each pair is solved from the lexicographically smaller pose to the
// larger (pairwise_kernels.hpp), so d(a, b) and d(b, a) are the same solve, on
// copies of the poses, so it is the solve a caller gets for those two vectors.
#include <algorithm>
#include <string>
#include <vector>

#include "pairwise_kernels.hpp"
#include "pairwise_tiles.hpp"
#include "posegeo/error.hpp"
#include "posegeo/geodesic.hpp"

namespace posegeo::detail {

void geodesic_distances(const Skeleton& s, const Rows& a, const Rows* b, const GeodesicOptions& options,
                        const KernelRun& run) {
  const Shape sh{a.rows(), b ? b->rows() : a.rows(), b == nullptr, run.out};
  if (sh.rows == 0 || sh.cols == 0) return;
  const Rows& bset = b ? *b : a;
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("geodesic: " + why);

  // Pair t of column c (symmetric: r < c) is task start[c] + r.
  std::vector<std::size_t> start(sh.cols + 1, 0);
  for (std::ptrdiff_t c = 0; c < sh.cols; ++c) start[c + 1] = start[c] + (sh.symmetric ? c : sh.rows);
  zero_diagonal(sh);
  run_tasks(
      start.back(), start.back(), run.threads, run.progress, [] { return 0; },
      [&](std::size_t task, int) -> std::size_t {
        const std::ptrdiff_t c = std::upper_bound(start.begin(), start.end(), task) - start.begin() - 1;
        const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(task - start[c]);
        const double* x = a.data() + r * a.outerStride();
        const double* y = bset.data() + c * bset.outerStride();
        const bool flip = lex_less(y, x, static_cast<int>(a.cols()));
        // (geodesic() copies its poses, so where the rows live does not matter.)
        const Eigen::Map<const Eigen::VectorXd> pa(flip ? y : x, a.cols()), pb(flip ? x : y, a.cols());
        const double d = geodesic(s, pa, pb, options).summary.length;
        run.out(r, c) = d;
        if (sh.symmetric) run.out(c, r) = d;
        return 1;
      });
}

}  // namespace posegeo::detail
