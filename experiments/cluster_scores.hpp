#pragma once
// Scores of two clusters against two classes, beside cluster_accuracy (the share of
// points in the right cluster under the best matching).
#include <algorithm>
#include <utility>
#include <vector>

namespace posegeo::experiments {

// Two clusters (labels 0/1) against two classes (0/1): the mean of the two class
// recalls under the better of the two matchings (0.5 for any split that ignores the
// classes), and the share of points in the smaller cluster.
inline std::pair<double, double> balanced_accuracy(const std::vector<int>& labels, const std::vector<int>& classes) {
  double c[2][2] = {{0, 0}, {0, 0}}, n_class[2] = {0, 0}, n_cluster[2] = {0, 0};
  for (std::size_t i = 0; i < labels.size(); ++i) {
    c[labels[i]][classes[i]] += 1;
    n_class[classes[i]] += 1;
    n_cluster[labels[i]] += 1;
  }
  const double same = 0.5 * (c[0][0] / n_class[0] + c[1][1] / n_class[1]);
  const double swapped = 0.5 * (c[1][0] / n_class[0] + c[0][1] / n_class[1]);
  return {std::max(same, swapped), std::min(n_cluster[0], n_cluster[1]) / static_cast<double>(labels.size())};
}

}  // namespace posegeo::experiments
