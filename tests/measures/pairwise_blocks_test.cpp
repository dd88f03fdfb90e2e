// Blocks of the symmetric matrix (pairwise_block_into, what the MPI driver runs
// per tile) are the whole matrix's bits for every metric, for block edges that
// are and are not multiples of the SIMD widths; matrix_blocks covers the upper
// triangle exactly once.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <set>
#include <string>

#include "cmu_data.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/core/error.hpp"
#include "measures/pairwise_blocks.hpp"  // (private: the block seam)
#include "posegeo/measures/pairwise.hpp"

namespace posegeo {
namespace {

TEST(MatrixBlocks, CoverTheUpperTriangleOnce) {
  for (Eigen::Index n : {0, 1, 7, 64, 65, 130})
    for (Eigen::Index edge : {1, 5, 8, 64, 200}) {
      std::set<std::pair<Eigen::Index, Eigen::Index>> seen;
      std::size_t pairs = 0;
      for (const MatrixBlock& b : matrix_blocks(n, edge)) {
        EXPECT_LE(b.row0, b.col0);
        EXPECT_LE(b.rows, edge);
        EXPECT_LE(b.cols, edge);
        pairs += b.pairs();
        for (Eigen::Index r = b.row0; r < b.row0 + b.rows; ++r)
          for (Eigen::Index c = b.col0; c < b.col0 + b.cols; ++c)
            if (r < c) {
              EXPECT_TRUE(seen.emplace(r, c).second) << r << "," << c << " twice";
            }
      }
      EXPECT_EQ(seen.size(), static_cast<std::size_t>(n * (n - (n > 0)) / 2)) << n << " " << edge;
      EXPECT_EQ(pairs, seen.size());
    }
}

TEST(MatrixBlocks, BlocksAreTheWholeMatrixBits) {
  const Skeleton s = read_asf(test::cmu("subjects/16/16.asf"));
  const Motion m = read_amc(test::cmu("subjects/16/16_35.amc.gz"), s);
  for (Metric metric : all_metrics()) {
    SCOPED_TRACE(std::string(metric_name(metric)));
    const int n = metric == Metric::Geodesic ? 11 : 53;
    RowMatrixXd t(n, s.dofs);
    for (int i = 0; i < n; ++i) t.row(i) = m.theta.row((i * 29) % m.frames());
    t.row(n - 1) = t.row(2);  // an exact repeat: a zero off the diagonal
    PairwiseOptions o;
    o.metric = metric;
    o.threads = 2;
    const Eigen::MatrixXd whole = pairwise_distances(s, t, o);
    for (Eigen::Index edge : {3, 8, 17}) {
      Eigen::MatrixXd assembled = Eigen::MatrixXd::Constant(n, n, -1.0);
      for (const MatrixBlock& b : matrix_blocks(n, edge)) {
        Eigen::MatrixXd block(b.rows, b.cols);
        pairwise_block_into(s, t, b, block, o);
        assembled.block(b.row0, b.col0, b.rows, b.cols) = block;
        assembled.block(b.col0, b.row0, b.cols, b.rows) = block.transpose();
      }
      EXPECT_EQ(std::memcmp(assembled.data(), whole.data(), sizeof(double) * n * n), 0) << "edge " << edge;
    }
  }
}

TEST(MatrixBlocks, RejectsBlocksBelowTheDiagonal) {
  const Skeleton s = read_asf(std::string(POSEGEO_TEST_DATA) + "/mini.asf");
  const RowMatrixXd t = RowMatrixXd::Zero(10, s.dofs);
  Eigen::MatrixXd out(3, 3);
  EXPECT_THROW(pairwise_block_into(s, t, {5, 3, 0, 3}, out), UsageError);
  EXPECT_THROW(pairwise_block_into(s, t, {8, 3, 8, 3}, out), UsageError);
  EXPECT_THROW(matrix_blocks(10, 0), UsageError);
}

}  // namespace
}  // namespace posegeo
