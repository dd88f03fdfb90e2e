#include "posegeo/learn/silhouette.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "python_oracle.hpp"

namespace posegeo {
namespace {

TEST(Silhouette, HandCaseOnALine) {
  // Points 0, 1, 10, 11 in clusters {0, 1}, {10, 11}.
  // Point 0: a = 1, b = (10 + 11)/2 = 10.5 -> s = 9.5/10.5. Point 1: a = 1, b = 9.5 -> 8.5/9.5.
  // By symmetry points 11 and 10 score the same as 0 and 1.
  const std::vector<double> x{0, 1, 10, 11};
  Eigen::MatrixXd D(4, 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) D(i, j) = std::abs(x[i] - x[j]);
  const double expected = (9.5 / 10.5 + 8.5 / 9.5) / 2;
  EXPECT_NEAR(silhouette_score(D, {7, 7, -2, -2}), expected, 1e-15);
  // A singleton cluster scores 0: {0}, {1}, {10, 11}.
  // Point 10: a = 1, b = min(10, 9) = 9 -> 8/9; point 11: a = 1, b = 10 -> 9/10.
  EXPECT_NEAR(silhouette_score(D, {0, 1, 2, 2}), (8.0 / 9 + 9.0 / 10) / 4, 1e-15);
}

TEST(Silhouette, RejectsWhatSklearnRejects) {
  const Eigen::MatrixXd D = Eigen::MatrixXd::Ones(3, 3) - Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(silhouette_score(D, {0, 0, 0}), std::invalid_argument);  // 1 label
  EXPECT_THROW(silhouette_score(D, {0, 1, 2}), std::invalid_argument);  // n labels
  EXPECT_THROW(silhouette_score(D, {0, 1}), std::invalid_argument);
  Eigen::MatrixXd diag = D;
  diag(1, 1) = 1e-3;
  EXPECT_THROW(silhouette_score(diag, {0, 0, 1}), std::invalid_argument);
  EXPECT_NO_THROW(silhouette_score(D, {0, 0, 1}));
}

TEST(Silhouette, MatchesSklearn) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> g;
  const int n = 90;
  Eigen::MatrixXd X(n, 3);
  std::vector<int> labels(n);
  for (int i = 0; i < n; ++i) {
    labels[i] = (i % 4) * 3 - 2;  // labels -2, 1, 4, 7
    for (int d = 0; d < 3; ++d) X(i, d) = g(rng) + (d == 0 ? 2.0 * (i % 4) : 0.0);
  }
  labels[5] = 100;  // a singleton cluster
  Eigen::MatrixXd D = test::euclidean_distances(X);
  // A non-metric (squared) matrix too: the score is defined for any precomputed matrix.
  const Eigen::MatrixXd D2 = D.cwiseAbs2();
  const char* script = R"(
import sys, numpy as np
from sklearn.metrics import silhouette_score
labels = np.loadtxt(sys.argv[2], dtype=int)
for path in (sys.argv[1], sys.argv[3]):
    print(repr(silhouette_score(np.loadtxt(path), labels, metric="precomputed")))
)";
  const std::vector<double> v = test::parse_numbers(
      test::run_python(script, {test::to_text(D), test::to_text(labels), test::to_text(D2)}));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(silhouette_score(D, labels), v[0], 1e-13);
  EXPECT_NEAR(silhouette_score(D2, labels), v[1], 1e-13);
}

}  // namespace
}  // namespace posegeo
