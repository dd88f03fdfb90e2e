#include "posegeo/learn/cluster_accuracy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace posegeo {
namespace {

// Best matching by trying every injective map of clusters to classes (or the reverse).
double brute_force(const std::vector<int>& clusters, const std::vector<int>& classes, int kc,
                   int ks) {
  const int N = std::max(kc, ks);
  std::vector<int> perm(N);
  std::iota(perm.begin(), perm.end(), 0);
  long best = 0;
  do {
    long hits = 0;  // cluster c -> class perm[c]; ids ≥ the real count are dummies
    for (std::size_t i = 0; i < clusters.size(); ++i) hits += perm[clusters[i]] == classes[i];
    best = std::max(best, hits);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return static_cast<double>(best) / static_cast<double>(clusters.size());
}

TEST(ClusterAccuracy, HandCases) {
  // Same partition under renamed labels.
  EXPECT_EQ(cluster_accuracy({5, 5, -1, -1, 9}, {0, 0, 1, 1, 2}), 1.0);
  // Cluster 1 = {2, 3} (classes 0, 1) is left without a class: 4 of 6.
  EXPECT_DOUBLE_EQ(cluster_accuracy({0, 0, 1, 1, 2, 2}, {0, 0, 0, 1, 1, 1}), 4.0 / 6.0);
  // Fewer clusters than classes: one cluster can match one class only.
  EXPECT_DOUBLE_EQ(cluster_accuracy({0, 0, 0, 0}, {0, 0, 1, 2}), 0.5);
  // Greedy (cluster 0 -> class 0, its largest count) would give 2; the best matching is
  // cluster 0 -> class 1 and cluster 1 -> class 0: 3.
  EXPECT_DOUBLE_EQ(cluster_accuracy({0, 0, 0, 1, 1}, {0, 0, 1, 0, 0}), 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(cluster_accuracy({0, 0, 0, 1, 1, 1}, {0, 1, 1, 0, 0, 2}), 4.0 / 6.0);
  EXPECT_EQ(cluster_accuracy({3}, {7}), 1.0);
  EXPECT_THROW(cluster_accuracy({0, 1}, {0}), std::invalid_argument);
  EXPECT_THROW(cluster_accuracy({}, {}), std::invalid_argument);
}

TEST(ClusterAccuracy, MatchesBruteForce) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    const int kc = 1 + trial % 6, ks = 1 + (trial / 6) % 5, n = 5 + trial % 37;
    std::uniform_int_distribution<int> c(0, kc - 1), s(0, ks - 1);
    std::vector<int> clusters(n), classes(n);
    for (int i = 0; i < n; ++i) {
      clusters[i] = c(rng);
      classes[i] = (i % 3 == 0) ? clusters[i] % ks : s(rng);  // partly agreeing
    }
    // Ids present may be fewer than kc/ks; brute force over the full id ranges is still exact.
    EXPECT_DOUBLE_EQ(cluster_accuracy(clusters, classes), brute_force(clusters, classes, kc, ks))
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace posegeo
