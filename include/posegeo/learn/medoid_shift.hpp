#pragma once
// Medoid-shift clustering (Sheikh, Khan & Kanade, "Mode-seeking by Medoidshifts", CVPR 2007)
// on a precomputed distance matrix.
//
// Gaussian kernel w_ik = exp(−D_ik² / (2h²)). Each point i moves to the medoid
//   m(i) = argmin_j Σ_k D_jk² · w_ik,
// all at once from one matrix product S = (D∘D)·W (m(i) = argmin of column i; ties -> the
// smallest j). Iterating m from every point reaches a fixed point m(p) = p, its mode; points
// sharing a mode form a cluster. (The kernel density never decreases along m, so the map has
// no cycles except through exact ties; should one occur, its smallest index is taken as the
// mode.) Cost: one n×n×n GEMM + n² exp per call.
#include <Eigen/Dense>
#include <optional>
#include <vector>

namespace posegeo {

struct MedoidShiftResult {
  std::vector<int> labels;  // per point: cluster 0..clusters−1, numbered in order of first
                            // appearance by point index (point 0 is in cluster 0)
  std::vector<int> modes;   // per cluster: the index of its mode (a fixed point of m)
  int clusters = 0;
};

// Throws std::invalid_argument when D is not square or bandwidth is not finite and > 0.
MedoidShiftResult medoid_shift(const Eigen::MatrixXd& D, double bandwidth);

// The shift map itself: m(i) for every point (for tests and diagnostics).
std::vector<int> medoid_shift_map(const Eigen::MatrixXd& D, double bandwidth);

// Bandwidth h giving exactly k clusters. The count is (mostly) non-increasing in h, so this
// brackets it between h_lo (every distinct point its own mode: h_lo = d_min / sqrt(2 ln n + 20),
// d_min the smallest positive distance, which makes every off-diagonal kernel weight < e^-10/n)
// and h_hi (4·d_max, doubled until it gives ≤ k clusters) and bisects in log h, stopping
// at the first h with k clusters. `steps` counts the bisection midpoints evaluated (the two
// bracket ends are not counted; a bracket end with k clusters is returned with steps = 0).
// std::nullopt when k < 1, k > n, or no h in `max_steps` bisection steps gives k.
struct BandwidthSearch {
  double bandwidth;
  MedoidShiftResult result;
  int steps;
};
std::optional<BandwidthSearch> bandwidth_for_clusters(const Eigen::MatrixXd& D, int k,
                                                      int max_steps = 60);

}  // namespace posegeo
