#pragma once
// The bandwidths of medoid-shift that give two clusters: the paper chose its
// bandwidth "to achieve the correct number of clusters" but not which of them.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "posegeo/learn/medoid_shift.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::experiments {

struct TwoClusterRange {
  // Bisection ends in log h: `low` gives ≤ 2 clusters and just below it > 2;
  // `high` gives ≥ 2 and just above it 1 (within a factor 1 + ~1e-6). The count is
  // mostly, not strictly, monotone in h, so a grid point inside may give another count.
  double low = 0, high = 0;
  std::vector<double> bandwidths;                    // `points` log-spaced from low to high
  std::vector<std::optional<MedoidShiftResult>> at;  // the result where it has 2 clusters
};

// `inside`: a bandwidth with exactly two clusters (bandwidth_for_clusters(D, 2)).
TwoClusterRange two_cluster_range(const Eigen::MatrixXd& D, double inside, int points, int steps = 24);

// The dofs of the bones at the body's ends, which move little however far their
// angles turn: wrists, hands, fingers, thumbs, toes (by bone name, either side).
std::vector<int> extremity_dofs(const Skeleton& s);

}  // namespace posegeo::experiments
