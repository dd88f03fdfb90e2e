#include "posegeo/learn/nearest_neighbour.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace posegeo {

std::vector<int> nearest_neighbours(const Eigen::MatrixXd& D, const std::vector<int>& queries,
                                    const std::vector<int>& references) {
  if (D.rows() != D.cols()) throw std::invalid_argument("nearest_neighbours: D is not square");
  if (references.empty()) throw std::invalid_argument("nearest_neighbours: no references");
  const auto n = static_cast<int>(D.rows());
  auto check = [n](int i, const char* what) {
    if (i < 0 || i >= n)
      throw std::invalid_argument(std::string("nearest_neighbours: ") + what + " index " +
                                  std::to_string(i) + " outside [0, " + std::to_string(n) + ")");
  };
  for (int r : references) check(r, "reference");
  for (int q : queries) check(q, "query");

  std::vector<int> chosen(queries.size());
  for (std::size_t a = 0; a < queries.size(); ++a) {
    const int q = queries[a];
    int best = references[0];
    double best_d = D(q, best);
    for (std::size_t b = 1; b < references.size(); ++b) {
      const int r = references[b];
      const double d = D(q, r);
      const bool better = std::isnan(d)        ? std::isnan(best_d) && r < best
                          : std::isnan(best_d) ? true
                                               : d < best_d || (d == best_d && r < best);
      if (better) {
        best = r;
        best_d = d;
      }
    }
    chosen[a] = best;
  }
  return chosen;
}

}  // namespace posegeo
