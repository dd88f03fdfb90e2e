#pragma once
// Clustering accuracy against known classes.
#include <vector>

namespace posegeo {

// Share of points in the right cluster under the best one-to-one matching of clusters to
// classes (maximum-weight assignment on the contingency table, Hungarian algorithm). Clusters
// left without a class (more clusters than classes) count as wrong. Labels are any integers.
// Throws std::invalid_argument when the sizes differ or are 0.
double cluster_accuracy(const std::vector<int>& clusters, const std::vector<int>& classes);

}  // namespace posegeo
