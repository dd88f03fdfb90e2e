// The matrix of a measure that has no kernel of its own (a registered one,
// metric_table.hpp): its pair function on every pair, one task per column.
#include "pairwise_kernels.hpp"
#include "pairwise_tiles.hpp"
#include "posegeo/measures/metric_table.hpp"

namespace posegeo::detail {

void pair_function_distances(const Skeleton& s, const Rows& a, const Rows* b, const MetricDefinition& def,
                             const MeasureSpec& spec, const KernelRun& run) {
  const Shape sh{a.rows(), b ? b->rows() : a.rows(), b == nullptr, run.out};
  if (sh.rows == 0 || sh.cols == 0) return;
  const Rows& bset = b ? *b : a;
  const int d = static_cast<int>(a.cols());
  zero_diagonal(sh);
  const std::size_t pairs = sh.symmetric ? static_cast<std::size_t>(sh.cols) * (sh.cols - 1) / 2
                                         : static_cast<std::size_t>(sh.rows) * sh.cols;
  run_tasks(
      static_cast<std::size_t>(sh.cols), pairs, run.threads, run.progress, [] { return 0; },
      [&](std::size_t task, int) -> std::size_t {
        const auto c = static_cast<std::ptrdiff_t>(task);
        const std::ptrdiff_t rows = sh.symmetric ? c : sh.rows;
        for (std::ptrdiff_t r = 0; r < rows; ++r) {
          const double* x = a.data() + r * a.outerStride();
          const double* y = bset.data() + c * bset.outerStride();
          // From the lexicographically smaller pose, as distance() takes a pair.
          const bool flip = lex_less(y, x, d);
          const Eigen::Map<const Eigen::VectorXd> pa(flip ? y : x, d), pb(flip ? x : y, d);
          const double v = def.pair(s, pa, pb, spec);
          run.out(r, c) = v;
          if (sh.symmetric) run.out(c, r) = v;
        }
        return static_cast<std::size_t>(rows);
      });
}

}  // namespace posegeo::detail
