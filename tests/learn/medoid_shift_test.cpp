#include "posegeo/learn/medoid_shift.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "posegeo/learn/cluster_accuracy.hpp"
#include "python_oracle.hpp"

namespace posegeo {
namespace {

using test::euclidean_distances;

// `per` points around each centre (2-D, unit standard deviation); classes[i] = blob of point i.
Eigen::MatrixXd blobs(const std::vector<Eigen::Vector2d>& centres, int per, unsigned seed,
                      std::vector<int>& classes, bool interleave = true) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  const int n = per * static_cast<int>(centres.size());
  Eigen::MatrixXd X(n, 2);
  classes.resize(n);
  for (int i = 0; i < n; ++i) {
    const int c = interleave ? i % static_cast<int>(centres.size()) : i / per;
    X.row(i) = centres[c].transpose() + Eigen::RowVector2d(g(rng), g(rng));
    classes[i] = c;
  }
  return euclidean_distances(X);
}

// m(i) straight from the definition, with a plain triple loop (no GEMM).
std::vector<int> naive_map(const Eigen::MatrixXd& D, double h, Eigen::MatrixXd& S) {
  const auto n = static_cast<int>(D.rows());
  S.resize(n, n);
  std::vector<int> m(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double s = 0;
      for (int k = 0; k < n; ++k) s += D(j, k) * D(j, k) * std::exp(-D(i, k) * D(i, k) / (2 * h * h));
      S(j, i) = s;
    }
    int best = 0;
    for (int j = 1; j < n; ++j)
      if (S(j, i) < S(best, i)) best = j;
    m[i] = best;
  }
  return m;
}

TEST(MedoidShift, MapMatchesDefinition) {
  std::vector<int> classes;
  const Eigen::MatrixXd D = blobs({{0, 0}, {4, 1}, {1, 5}}, 20, 3, classes);
  for (double h : {0.3, 1.0, 2.5, 10.0}) {
    Eigen::MatrixXd S;
    const std::vector<int> expected = naive_map(D, h, S);
    const std::vector<int> got = medoid_shift_map(D, h);
    for (int i = 0; i < D.rows(); ++i) {
      if (got[i] == expected[i]) continue;
      // Only a rounding-level near-tie may differ.
      EXPECT_NEAR(S(got[i], i), S(expected[i], i), 1e-12 * S(expected[i], i))
          << "h " << h << " point " << i;
    }
  }
}

TEST(MedoidShift, ModesAreFixedPointsAndLabelsFollowTheMap) {
  std::vector<int> classes;
  const Eigen::MatrixXd D = blobs({{0, 0}, {3, 0}, {0, 3}, {3, 3}}, 15, 5, classes);
  for (double h : {0.2, 0.7, 1.5, 4.0}) {
    const std::vector<int> m = medoid_shift_map(D, h);
    const MedoidShiftResult r = medoid_shift(D, h);
    ASSERT_EQ(r.labels.size(), m.size());
    ASSERT_EQ(static_cast<int>(r.modes.size()), r.clusters);
    for (int c = 0; c < r.clusters; ++c) {
      EXPECT_EQ(m[r.modes[c]], r.modes[c]) << "mode of cluster " << c << " is not a fixed point";
      EXPECT_EQ(r.labels[r.modes[c]], c);
    }
    int next = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
      EXPECT_EQ(r.labels[i], r.labels[m[i]]) << "a point and its medoid share a cluster";
      EXPECT_LE(r.labels[i], next) << "labels numbered by first appearance";
      if (r.labels[i] == next) ++next;
    }
    EXPECT_EQ(next, r.clusters);
  }
}

TEST(MedoidShift, TwoSeparatedBlobsGiveTwoClusters) {
  std::vector<int> classes;
  const Eigen::MatrixXd D = blobs({{0, 0}, {20, 0}}, 40, 7, classes);
  const MedoidShiftResult r = medoid_shift(D, 3.0);
  EXPECT_EQ(r.clusters, 2);
  EXPECT_EQ(cluster_accuracy(r.labels, classes), 1.0);

  const auto search = bandwidth_for_clusters(D, 2);
  ASSERT_TRUE(search.has_value());
  EXPECT_EQ(search->result.clusters, 2);
  EXPECT_EQ(cluster_accuracy(search->result.labels, classes), 1.0);
  EXPECT_GT(search->bandwidth, 0.0);
  // The reported result is what medoid_shift gives at the reported bandwidth.
  EXPECT_EQ(medoid_shift(D, search->bandwidth).labels, search->result.labels);
}

TEST(MedoidShift, ExtremeBandwidths) {
  std::vector<int> classes;
  const Eigen::MatrixXd D = blobs({{0, 0}, {5, 5}}, 12, 9, classes);
  const auto n = static_cast<int>(D.rows());
  // Tiny h: every point its own medoid, labels 0..n-1 in order.
  const MedoidShiftResult tiny = medoid_shift(D, 1e-3);
  EXPECT_EQ(tiny.clusters, n);
  for (int i = 0; i < n; ++i) EXPECT_EQ(tiny.labels[i], i);
  // Huge h: uniform weights, every point moves to the global medoid argmin_j Σ_k D_jk².
  const MedoidShiftResult huge = medoid_shift(D, 1e9);
  EXPECT_EQ(huge.clusters, 1);
  Eigen::Index medoid = 0;
  D.cwiseAbs2().rowwise().sum().minCoeff(&medoid);
  EXPECT_EQ(huge.modes[0], medoid);
}

TEST(MedoidShift, BandwidthSearchForSeveralK) {
  std::vector<int> classes;
  const Eigen::MatrixXd D = blobs({{0, 0}, {12, 0}, {0, 12}}, 20, 11, classes, false);
  const auto n = static_cast<int>(D.rows());
  for (int k : {1, 3, n}) {
    const auto s = bandwidth_for_clusters(D, k);
    ASSERT_TRUE(s.has_value()) << "k " << k;
    EXPECT_EQ(s->result.clusters, k);
    EXPECT_EQ(medoid_shift(D, s->bandwidth).clusters, k);
    EXPECT_LE(s->steps, 60);
  }
  const auto three = bandwidth_for_clusters(D, 3);
  EXPECT_EQ(cluster_accuracy(three->result.labels, classes), 1.0);
  EXPECT_FALSE(bandwidth_for_clusters(D, 0).has_value());
  EXPECT_FALSE(bandwidth_for_clusters(D, n + 1).has_value());
  // A k the search cannot reach within its steps.
  EXPECT_FALSE(bandwidth_for_clusters(D, n / 2, 0).has_value());
}

TEST(MedoidShift, DuplicatePointsAndDegenerateInput) {
  // Two exact copies of each of three points: duplicates always share a medoid (ties -> the
  // smaller index), so at most 3 clusters.
  Eigen::MatrixXd X(6, 1);
  X << 0, 0, 5, 5, 11, 11;
  const Eigen::MatrixXd D = euclidean_distances(X);
  const MedoidShiftResult r = medoid_shift(D, 0.01);
  EXPECT_EQ(r.clusters, 3);
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 1, 1, 2, 2}));
  EXPECT_EQ(r.modes, (std::vector<int>{0, 2, 4}));
  EXPECT_FALSE(bandwidth_for_clusters(D, 4).has_value());
  EXPECT_TRUE(bandwidth_for_clusters(D, 3).has_value());

  EXPECT_EQ(medoid_shift(Eigen::MatrixXd(0, 0), 1.0).clusters, 0);
  const auto same = bandwidth_for_clusters(Eigen::MatrixXd::Zero(4, 4), 1);
  ASSERT_TRUE(same.has_value());
  EXPECT_EQ(same->result.clusters, 1);
  EXPECT_THROW(medoid_shift(D, 0.0), std::invalid_argument);
  EXPECT_THROW(medoid_shift(D, std::nan("")), std::invalid_argument);
  EXPECT_THROW(medoid_shift(Eigen::MatrixXd::Zero(2, 3), 1.0), std::invalid_argument);
}

// An independent implementation in numpy (S = D²·W, column argmin, follow to fixed points).
TEST(MedoidShift, MatchesNumpyImplementation) {
  std::vector<int> classes;
  const Eigen::MatrixXd D = blobs({{0, 0}, {6, 0}, {3, 5}}, 30, 13, classes);
  const char* script = R"(
import sys, numpy as np
D = np.loadtxt(sys.argv[1])
for h in (0.5, 1.5, 4.0):
    W = np.exp(-D**2 / (2 * h * h))
    m = np.argmin(D**2 @ W, axis=0)
    mode = []
    for i in range(len(m)):
        j = i
        while m[j] != j:
            j = m[j]
        mode.append(j)
    first = {}
    print(" ".join(str(first.setdefault(x, len(first))) for x in mode))
)";
  const std::vector<double> v = test::parse_numbers(test::run_python(script, {test::to_text(D)}));
  const auto n = static_cast<std::size_t>(D.rows());
  ASSERT_EQ(v.size(), 3 * n);
  int row = 0;
  for (double h : {0.5, 1.5, 4.0}) {
    const MedoidShiftResult r = medoid_shift(D, h);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(r.labels[i], v[row * n + i]) << "h " << h;
    ++row;
  }
}

}  // namespace
}  // namespace posegeo
