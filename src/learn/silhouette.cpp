#include "posegeo/learn/silhouette.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace posegeo {

double silhouette_score(const Eigen::MatrixXd& D, const std::vector<int>& labels) {
  if (D.rows() != D.cols()) throw std::invalid_argument("silhouette_score: D is not square");
  const auto n = static_cast<Eigen::Index>(labels.size());
  if (D.rows() != n)
    throw std::invalid_argument("silhouette_score: " + std::to_string(labels.size()) +
                                " labels for a " + std::to_string(D.rows()) + "-point matrix");
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::abs(D(i, i)) > 100 * std::numeric_limits<double>::epsilon())
      throw std::invalid_argument("silhouette_score: non-zero diagonal in the distance matrix");

  // Encode labels as 0..c-1 (sorted, as sklearn's LabelEncoder).
  std::vector<int> classes(labels);
  std::sort(classes.begin(), classes.end());
  classes.erase(std::unique(classes.begin(), classes.end()), classes.end());
  const auto c = static_cast<Eigen::Index>(classes.size());
  if (c < 2 || c > n - 1)
    throw std::invalid_argument("silhouette_score: " + std::to_string(c) +
                                " labels; valid values are 2 to n_samples - 1");
  std::vector<Eigen::Index> code(labels.size());
  Eigen::VectorXd size = Eigen::VectorXd::Zero(c);
  for (Eigen::Index i = 0; i < n; ++i) {
    code[i] = std::lower_bound(classes.begin(), classes.end(), labels[i]) - classes.begin();
    size[code[i]] += 1;
  }

  Eigen::VectorXd to_cluster(c);
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    to_cluster.setZero();
    for (Eigen::Index j = 0; j < n; ++j) to_cluster[code[j]] += D(i, j);
    const Eigen::Index own = code[i];
    if (size[own] <= 1) continue;  // singleton cluster: s = 0
    const double a = to_cluster[own] / (size[own] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < c; ++k)
      if (k != own) b = std::min(b, to_cluster[k] / size[k]);
    const double denom = std::max(a, b);
    if (denom > 0) total += (b - a) / denom;
  }
  return total / static_cast<double>(n);
}

}  // namespace posegeo
