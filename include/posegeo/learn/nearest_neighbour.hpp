#pragma once
// 1-nearest-neighbour classification on a precomputed distance matrix.
#include <Eigen/Dense>
#include <vector>

namespace posegeo {

// For each query row q, the reference r (an index into D, from `references`) minimising
// D(q, r); ties go to the smaller index r. NaN distances never win unless every candidate is
// NaN. A query that is itself a reference finds itself (distance 0): leave it out of
// `references` for leave-one-out. Returns one reference index per query, in query order.
// Throws std::invalid_argument when D is not square, `references` is empty, or an index is
// out of range.
std::vector<int> nearest_neighbours(const Eigen::MatrixXd& D, const std::vector<int>& queries,
                                    const std::vector<int>& references);

}  // namespace posegeo
