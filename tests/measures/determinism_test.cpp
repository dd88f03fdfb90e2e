// Distance matrices are the same bits for any thread count (the brief's rule):
// every metric, 1, 2 and 7 threads, on real CMU poses and on a hand-written
// skeleton, symmetric and cross matrices; n is not a multiple of any tile or
// SIMD width so that every remainder path runs. The values are also checked
// against the single-pair measures (an independent code path).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "cmu_data.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/measures/pairwise.hpp"

namespace posegeo {
namespace {

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

// `n` frames spread over a CMU trial (from `first` on), with an exact repeat.
RowMatrixXd cmu_poses(const Skeleton& s, int n, int first) {
  const Motion m = read_amc(test::cmu("subjects/16/16_35.amc.gz"), s);
  RowMatrixXd t(n, s.dofs);
  for (int i = 0; i < n; ++i) t.row(i) = m.theta.row((first + i * 37) % m.frames());
  if (n > 4) t.row(n - 1) = t.row(1);
  return t;
}

RowMatrixXd random_poses(const Skeleton& s, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  RowMatrixXd t(n, s.dofs);
  for (Eigen::Index i = 0; i < t.size(); ++i) t.data()[i] = u(rng);
  return t;
}

int poses_for(Metric m) { return m == Metric::Geodesic ? 6 : 45; }

void expect_thread_independent(const Skeleton& s, const RowMatrixXd& thetas, const RowMatrixXd& other) {
  for (Metric metric : all_metrics()) {
    SCOPED_TRACE(std::string(metric_name(metric)));
    const int n = std::min<int>(poses_for(metric), static_cast<int>(thetas.rows()));
    const RowMatrixXd a = thetas.topRows(n);
    const int nb = metric == Metric::Geodesic ? 3 : n - 1;
    const RowMatrixXd b = other.topRows(std::min<int>(nb, static_cast<int>(other.rows())));
    PairwiseOptions o;
    o.metric = metric;
    o.segments = 10;
    std::vector<Eigen::MatrixXd> sym, cross;
    for (int threads : {1, 2, 7}) {
      o.threads = threads;
      sym.push_back(pairwise_distances(s, a, o));
      cross.push_back(cross_distances(s, a, b, o));
    }
    for (std::size_t k = 1; k < sym.size(); ++k) {
      EXPECT_TRUE(same_bits(sym[0], sym[k])) << "symmetric matrix differs between 1 and " << (k == 1 ? 2 : 7)
                                             << " threads";
      EXPECT_TRUE(same_bits(cross[0], cross[k])) << "cross matrix differs between 1 and " << (k == 1 ? 2 : 7)
                                                 << " threads";
    }
    // Shape, zero diagonal, exact symmetry; and the single-pair measures agree.
    const Eigen::MatrixXd& D = sym[0];
    ASSERT_EQ(D.rows(), n);
    EXPECT_TRUE(D.allFinite());
    MeasureOptions mo;
    mo.segments = 10;
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(D(i, i), 0.0);
      for (int j = 0; j < n; ++j) {
        EXPECT_EQ(D(i, j), D(j, i));
        if (j <= i || (metric == Metric::Geodesic && j > i + 2)) continue;
        const double ref = distance(s, metric, a.row(i).transpose(), a.row(j).transpose(), mo);
        // The matrix solves each geodesic from the lexicographically smaller pose.
        const double tol = metric == Metric::Geodesic ? 1e-6 : 1e-9;
        EXPECT_NEAR(D(i, j), ref, tol * (1 + ref)) << i << "," << j;
      }
    }
    for (int i = 0; i < cross[0].rows(); ++i)
      for (int j = 0; j < cross[0].cols(); ++j)
        if (metric != Metric::Geodesic || i == j) {
          EXPECT_NEAR(cross[0](i, j), distance(s, metric, a.row(i).transpose(), b.row(j).transpose(), mo),
                      (metric == Metric::Geodesic ? 1e-6 : 1e-9) * (1 + cross[0](i, j)))
              << i << "," << j;
        }
  }
}

TEST(Determinism, CmuPosesAnyThreadCount) {
  const Skeleton s = read_asf(test::cmu("subjects/16/16.asf"));
  const RowMatrixXd poses = cmu_poses(s, 45, 0);
  const RowMatrixXd other = cmu_poses(s, 44, 5);
  expect_thread_independent(s, poses, other);
}

TEST(Determinism, HandWrittenSkeletonAnyThreadCount) {
  const Skeleton s = read_asf(std::string(POSEGEO_TEST_DATA) + "/mini.asf");
  expect_thread_independent(s, random_poses(s, 45, 1), random_poses(s, 44, 2));
}

// Repeated calls with the same thread count give the same bits too (no state
// carried between calls, e.g. in thread-local scratch sized by an earlier call).
TEST(Determinism, RepeatedCallsAndInterleavedSkeletons) {
  const Skeleton cmu = read_asf(test::cmu("subjects/16/16.asf"));
  const Skeleton mini = read_asf(std::string(POSEGEO_TEST_DATA) + "/mini.asf");
  const RowMatrixXd a = random_poses(cmu, 23, 3), b = random_poses(mini, 23, 4);
  PairwiseOptions o;
  o.metric = Metric::GeodesicApprox;
  o.threads = 2;
  const Eigen::MatrixXd first = pairwise_distances(cmu, a, o);
  (void)pairwise_distances(mini, b, o);
  EXPECT_TRUE(same_bits(first, pairwise_distances(cmu, a, o)));
  o.metric = Metric::Spheres;
  const Eigen::MatrixXd sph = pairwise_distances(mini, b, o);
  (void)pairwise_distances(cmu, a, o);
  EXPECT_TRUE(same_bits(sph, pairwise_distances(mini, b, o)));
}

}  // namespace
}  // namespace posegeo
