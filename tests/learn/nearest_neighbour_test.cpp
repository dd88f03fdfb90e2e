#include "posegeo/learn/nearest_neighbour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace posegeo {
namespace {

TEST(NearestNeighbours, HandCaseWithTies) {
  // Points on a line: 0, 1, 3, 4, 6.
  const std::vector<double> x{0, 1, 3, 4, 6};
  Eigen::MatrixXd D(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) D(i, j) = std::abs(x[i] - x[j]);
  // Query 2 (at 3) from references {4, 0} (at 6 and 0): both at distance 3 -> index 0, even
  // though 4 is listed first. Query 1 (at 1) -> 0; query 3 (at 4) -> 4 (6 is 2 away, 0 is 4).
  EXPECT_EQ(nearest_neighbours(D, {2, 1, 3}, {4, 0}), (std::vector<int>{0, 0, 4}));
  // A query that is a reference finds itself.
  EXPECT_EQ(nearest_neighbours(D, {1}, {0, 1, 2}), (std::vector<int>{1}));
  EXPECT_TRUE(nearest_neighbours(D, {}, {0}).empty());
}

TEST(NearestNeighbours, MatchesBruteForceOnRandomMatrix) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> small(0, 5);  // many exact ties
  const int n = 60;
  Eigen::MatrixXd D(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) D(i, j) = small(rng);
  std::vector<int> queries, references;
  for (int i = 0; i < n; ++i) (i % 3 == 0 ? queries : references).push_back(i);
  std::shuffle(references.begin(), references.end(), rng);
  const std::vector<int> got = nearest_neighbours(D, queries, references);
  for (std::size_t a = 0; a < queries.size(); ++a) {
    int best = -1;
    for (int r = 0; r < n; ++r) {  // ascending scan: the first minimum is the smallest index
      if (std::find(references.begin(), references.end(), r) == references.end()) continue;
      if (best < 0 || D(queries[a], r) < D(queries[a], best)) best = r;
    }
    EXPECT_EQ(got[a], best) << "query " << queries[a];
  }
}

TEST(NearestNeighbours, NanAndErrors) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Constant(3, 3, std::nan(""));
  EXPECT_EQ(nearest_neighbours(D, {0}, {2, 1}), (std::vector<int>{1}));  // all NaN: smallest
  D(0, 2) = 5.0;
  EXPECT_EQ(nearest_neighbours(D, {0}, {1, 2}), (std::vector<int>{2}));  // NaN never wins
  EXPECT_THROW(nearest_neighbours(D, {0}, {}), std::invalid_argument);
  EXPECT_THROW(nearest_neighbours(D, {3}, {0}), std::invalid_argument);
  EXPECT_THROW(nearest_neighbours(D, {0}, {-1}), std::invalid_argument);
  EXPECT_THROW(nearest_neighbours(Eigen::MatrixXd::Zero(2, 3), {0}, {1}), std::invalid_argument);
}

}  // namespace
}  // namespace posegeo
