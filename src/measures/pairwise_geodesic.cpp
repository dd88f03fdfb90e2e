// geodesic matrices: one trust-region solve (geodesic.hpp) per pair.
//
// Solves take milliseconds and vary a lot, so every pair is its own task
// (dynamic). Each pair is solved from the lexicographically smaller pose to the
// larger (pairwise_kernels.hpp), so d(a, b) and d(b, a) are the same solve, on
// copies of the poses, so it is the solve a caller gets for those two vectors.
//
// With a warm start every output row is one task instead: its pairs are solved
// in column order from the row's pose, each started from the previous pair's
// curve moved to the new end. A row's values depend on the row alone, so the
// matrix is still the same bits for any thread count; the rows of a symmetric
// matrix shrink from the first to the last, so the longest go out first.
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "pairwise_kernels.hpp"
#include "pairwise_tiles.hpp"
#include "posegeo/error.hpp"
#include "posegeo/geodesic.hpp"

namespace posegeo::detail {

void geodesic_distances(const Skeleton& s, const Rows& a, const Rows* b, const GeodesicOptions& options,
                        const GeodesicMatrixRun& how, const KernelRun& run) {
  const Shape sh{a.rows(), b ? b->rows() : a.rows(), b == nullptr, run.out};
  if (sh.rows == 0 || sh.cols == 0) return;
  const Rows& bset = b ? *b : a;
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("geodesic: " + why);
  const int d = static_cast<int>(a.cols());
  auto store = [&](std::ptrdiff_t r, std::ptrdiff_t c, double v) {
    run.out(r, c) = v;
    if (sh.symmetric) run.out(c, r) = v;
  };
  // Each solve's status by its task and pair, counted once all are done (the
  // strings fit the small-string buffer: no allocation per pair).
  std::vector<std::vector<std::string>> statuses;
  zero_diagonal(sh);

  if (!how.warm_start) {
    // Pair t of column c (symmetric: r < c) is task start[c] + r.
    std::vector<std::size_t> start(sh.cols + 1, 0);
    for (std::ptrdiff_t c = 0; c < sh.cols; ++c) start[c + 1] = start[c] + (sh.symmetric ? c : sh.rows);
    if (how.status_counts) statuses.assign(start.back(), std::vector<std::string>(1));
    run_tasks(
        start.back(), start.back(), run.threads, run.progress, [] { return 0; },
        [&](std::size_t task, int) -> std::size_t {
          const std::ptrdiff_t c = std::upper_bound(start.begin(), start.end(), task) - start.begin() - 1;
          const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(task - start[c]);
          const double* x = a.data() + r * a.outerStride();
          const double* y = bset.data() + c * bset.outerStride();
          const bool flip = lex_less(y, x, d);
          // (geodesic() copies its poses, so where the rows live does not matter.)
          const Eigen::Map<const Eigen::VectorXd> pa(flip ? y : x, d), pb(flip ? x : y, d);
          const Geodesic g = geodesic(s, pa, pb, options);
          store(r, c, g.summary.length);
          if (how.status_counts) statuses[task][0] = g.summary.status;
          return 1;
        });
  } else {
    const int N = options.segments;
    if (how.status_counts) statuses.resize(sh.rows);
    run_tasks(
        sh.rows, total_pairs(sh), run.threads, run.progress, [] { return 0; },
        [&](std::size_t task, int) -> std::size_t {
          const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(task), first = sh.symmetric ? r + 1 : 0;
          const Eigen::VectorXd x = a.row(r).transpose();
          Eigen::VectorXd y, previous;
          RowMatrixXd curve;
          if (how.status_counts) statuses[task].reserve(sh.cols - first);
          for (std::ptrdiff_t c = first; c < sh.cols; ++c) {
            y = bset.row(c).transpose();
            if (c > first)  // the last curve, its end moved from the last pose to this one
              for (int n = 1; n < N; ++n) curve.row(n) += (static_cast<double>(n) / N) * (y - previous).transpose();
            const Geodesic g = c > first ? geodesic_from(s, x, y, curve, options) : geodesic(s, x, y, options);
            store(r, c, g.summary.length);
            if (how.status_counts) statuses[task].push_back(g.summary.status);
            curve = g.curve;
            previous.swap(y);
          }
          return static_cast<std::size_t>(sh.cols - first);
        });
  }
  if (how.status_counts)
    for (const auto& list : statuses)
      for (const std::string& status : list) ++(*how.status_counts)[status];
}

}  // namespace posegeo::detail
