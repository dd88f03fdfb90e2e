#pragma once
// The MPI driver's seam into the matrix engine (src/mpi; private: posegeo_internal).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "posegeo/measures/pairwise.hpp"

namespace posegeo {

// The symmetric matrix in blocks, for splitting one matrix over processes (the
// MPI driver, src/mpi): block (row0, col0) holds rows row0… and columns col0… of
// pairwise_distances(thetas). Only blocks on or above the diagonal (row0 ≤ col0)
// are listed; the others are their transposes.
struct MatrixBlock {
  Eigen::Index row0 = 0, rows = 0, col0 = 0, cols = 0;
  std::size_t pairs() const;  // distinct pairs the block holds (a diagonal block: rows·(rows − 1)/2)
};
// The blocks of edge `edge` (the last row and column of blocks may be smaller)
// covering the upper triangle of an n × n matrix, the costliest first: the full
// blocks column by column, then the diagonal blocks.
std::vector<MatrixBlock> matrix_blocks(Eigen::Index n, Eigen::Index edge);
// Fills `out` (block.rows × block.cols) with the block of pairwise_distances(s,
// thetas, options): the same bits, whatever the blocks (each pair's value depends
// on its two poses only). Arguments are checked as pairwise_distances checks them.
void pairwise_block_into(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas, const MatrixBlock& block,
                         Eigen::Ref<Eigen::MatrixXd> out, const PairwiseOptions& options = {});

}  // namespace posegeo
