// Blocks of the symmetric distance matrix (pairwise.hpp): a diagonal block is the
// symmetric matrix of its rows, any other the cross matrix of its rows and
// columns; both run the same kernels as the whole matrix, so a block is the
// whole matrix's bits (tests/measures/pairwise_blocks_test.cpp).
#include <algorithm>
#include <string>

#include "posegeo/core/error.hpp"
#include "measures/pairwise_blocks.hpp"  // (private: the block seam)
#include "posegeo/measures/pairwise.hpp"

namespace posegeo {

std::size_t MatrixBlock::pairs() const {
  const auto r = static_cast<std::size_t>(rows), c = static_cast<std::size_t>(cols);
  return row0 == col0 ? r * (r - (r > 0)) / 2 : r * c;
}

std::vector<MatrixBlock> matrix_blocks(Eigen::Index n, Eigen::Index edge) {
  if (n < 0 || edge < 1) throw UsageError("matrix_blocks: n must be ≥ 0 and edge ≥ 1");
  std::vector<MatrixBlock> full, diagonal;
  for (Eigen::Index c = 0; c < n; c += edge) {
    const Eigen::Index cols = std::min(edge, n - c);
    for (Eigen::Index r = 0; r < c; r += edge) full.push_back({r, std::min(edge, n - r), c, cols});
    diagonal.push_back({c, cols, c, cols});
  }
  // Costliest first, so that dynamic hand-out ends with the small ones (the last
  // column of blocks is narrower: stable sort by size keeps the order otherwise).
  std::stable_sort(full.begin(), full.end(),
                   [](const MatrixBlock& a, const MatrixBlock& b) { return a.pairs() > b.pairs(); });
  full.insert(full.end(), diagonal.begin(), diagonal.end());
  return full;
}

void pairwise_block_into(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas, const MatrixBlock& b,
                         Eigen::Ref<Eigen::MatrixXd> out, const PairwiseOptions& options) {
  const Eigen::Index n = thetas.rows();
  if (b.row0 < 0 || b.col0 < 0 || b.rows < 0 || b.cols < 0 || b.row0 + b.rows > n || b.col0 + b.cols > n ||
      (b.row0 == b.col0 && b.rows != b.cols) || (b.row0 != b.col0 && b.row0 + b.rows > b.col0))
    throw UsageError("pairwise_block_into: block (" + std::to_string(b.row0) + ", " + std::to_string(b.col0) + ") " +
                     std::to_string(b.rows) + " × " + std::to_string(b.cols) +
                     " is not a block on or above the diagonal of a " + std::to_string(n) + " × " +
                     std::to_string(n) + " matrix");
  // A warm-started row's values depend on where the row starts: not the whole matrix's bits.
  if (options.geodesic_warm_start && options.metric == Metric::Geodesic)
    throw UsageError("pairwise_block_into: geodesic_warm_start is for whole matrices only");
  if (b.row0 == b.col0)
    pairwise_distances_into(s, thetas.middleRows(b.row0, b.rows), out, options);
  else
    cross_distances_into(s, thetas.middleRows(b.row0, b.rows), thetas.middleRows(b.col0, b.cols), out, options);
}

}  // namespace posegeo
