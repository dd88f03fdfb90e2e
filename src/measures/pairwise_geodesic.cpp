// geodesic matrices: one trust-region solve (geodesic.hpp) per pair.
//
// Solves take milliseconds and vary a lot, so every pair is its own task
// (dynamic). Each pair is solved from the lexicographically smaller pose to the
// larger (pairwise_kernels.hpp), so d(a, b) and d(b, a) are the same solve, on
// copies of the poses, so it is the solve a caller gets for those two vectors.
//
// With a warm start every 16 × 16 tile of the output is one task instead: its
// pairs are solved row by row from the row's pose, each started from its left
// or upper neighbour's curve moved to its own ends (the one with the lower E;
// geodesic_from keeps the line where that is better still). A tile's values
// depend on the tile alone, so the matrix is still the same bits for any
// thread count.
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "pairwise_kernels.hpp"
#include "pairwise_tiles.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/measures/geodesic.hpp"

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
          if (how.status_counts) statuses[task][0] = geodesic_status_name(g.summary.status);
          return 1;
        });
  } else {
    // Tiles of kWarmTile × kWarmTile, each one task solved row by row; a pair
    // starts from the curve of its left (r, c − 1) or upper (r − 1, c) neighbour
    // in the tile, whichever has the lower E once moved to this pair's ends.
    constexpr std::ptrdiff_t kWarmTile = 16;
    const int N = options.segments;
    const std::vector<std::pair<int, int>> tiles = tile_list(sh, kWarmTile);
    if (how.status_counts) statuses.resize(tiles.size());
    run_tasks(
        tiles.size(), total_pairs(sh), run.threads, run.progress, [] { return 0; },
        [&](std::size_t task, int) -> std::size_t {
          const std::ptrdiff_t r0 = tiles[task].first * kWarmTile, c0 = tiles[task].second * kWarmTile;
          const std::ptrdiff_t r1 = std::min(r0 + kWarmTile, sh.rows), c1 = std::min(c0 + kWarmTile, sh.cols);
          // The curves of the tile's previous row and of this one (empty: no solve there).
          std::vector<RowMatrixXd> above(c1 - c0), here(c1 - c0);
          RowMatrixXd left_start, up_start;
          std::size_t pairs = 0;
          for (std::ptrdiff_t r = r0; r < r1; ++r) {
            const Eigen::VectorXd x = a.row(r).transpose();
            for (std::ptrdiff_t c = c0; c < c1; ++c) {
              RowMatrixXd& mine = here[c - c0];
              if (sh.symmetric && c <= r) {
                mine.resize(0, 0);
                continue;
              }
              const Eigen::VectorXd y = bset.row(c).transpose();
              const RowMatrixXd* start = nullptr;
              double best = 0;
              auto consider = [&](RowMatrixXd& candidate) {
                const double e = curve_energy(s, candidate);
                if (!start || e < best) start = &candidate, best = e;
              };
              if (c > c0 && here[c - c0 - 1].size() > 0) {  // the end moved from θ_{c−1} to θ_c
                left_start = here[c - c0 - 1];
                const Eigen::RowVectorXd shift = (y - bset.row(c - 1).transpose()).transpose();
                for (int n = 1; n < N; ++n) left_start.row(n) += (static_cast<double>(n) / N) * shift;
                left_start.row(N) = y.transpose();
                consider(left_start);
              }
              if (r > r0 && above[c - c0].size() > 0) {  // the start moved from θ_{r−1} to θ_r
                up_start = above[c - c0];
                const Eigen::RowVectorXd shift = (x - a.row(r - 1).transpose()).transpose();
                for (int n = 1; n < N; ++n) up_start.row(n) += (1 - static_cast<double>(n) / N) * shift;
                up_start.row(0) = x.transpose();
                consider(up_start);
              }
              Geodesic g = start ? geodesic_from(s, x, y, *start, options) : geodesic(s, x, y, options);
              store(r, c, g.summary.length);
              if (how.status_counts) statuses[task].push_back(std::string(geodesic_status_name(g.summary.status)));
              mine = std::move(g.curve);
              ++pairs;
            }
            above.swap(here);
          }
          return pairs;
        });
  }
  if (how.status_counts)
    for (const auto& list : statuses)
      for (const std::string& status : list) ++(*how.status_counts)[status];
}

}  // namespace posegeo::detail
