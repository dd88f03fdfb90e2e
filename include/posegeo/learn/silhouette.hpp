#pragma once
// Mean silhouette coefficient (Rousseeuw 1987) on a precomputed distance matrix.
#include <Eigen/Dense>
#include <vector>

namespace posegeo {

// As sklearn.metrics.silhouette_score(D, labels, metric="precomputed"): for each point,
// a = mean distance to the other members of its cluster, b = the smallest mean distance to the
// members of another cluster, s = (b − a) / max(a, b) (0 when that is 0/0); points of singleton
// clusters score 0; the result is the mean of s. Labels are any integers.
// Throws std::invalid_argument (as sklearn raises ValueError) when D is not square, labels do
// not match D, the number of distinct labels is not in [2, n − 1], or |D_ii| > 100·eps.
double silhouette_score(const Eigen::MatrixXd& D, const std::vector<int>& labels);

}  // namespace posegeo
