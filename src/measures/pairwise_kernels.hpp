#pragma once
// The distance-matrix kernels behind pairwise.hpp (private to src/measures).
//
// Each fills out(r, c) = d(a_r, b_c) for the rows of `a` (output rows) and of
// `b` (output columns), or, when b is null, the symmetric matrix over the rows
// of `a`: the pairs r < c are computed once and mirrored, the diagonal is 0.
// Inputs are checked by the caller (pairwise.cpp).
#include <Eigen/Core>
#include <map>
#include <string>

#include "pairwise_parallel.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {
struct MetricDefinition;
struct MeasureSpec;
}  // namespace posegeo

namespace posegeo::detail {

// Poses or feature rows: row-major, any outer stride (no copy of the caller's matrix).
using Rows = Eigen::Ref<const RowMatrixXd>;

struct KernelRun {
  OutView out;
  int threads = 1;
  Progress progress;
};

// ‖x − y‖₂ between rows (angle: θ rows; position: F rows), direct differences.
void euclidean_distances(const Rows& a, const Rows* b, const KernelRun& run);

// spheres: rows are poses θ.
void spheres_distances(const Skeleton& s, const Rows& a, const Rows* b, const KernelRun& run);

// geodesic-approx with N segments: rows are poses θ.
void line_distances(const Skeleton& s, const Rows& a, const Rows* b, int segments,
                    const KernelRun& run);

// geodesic (geodesic.hpp) per pair: cold (each pair from the line, distance()'s
// bits) or warm-started along each row (PairwiseOptions::geodesic_warm_start);
// status_counts, if set, receives the count of every status.
struct GeodesicMatrixRun {
  bool warm_start = false;
  std::map<std::string, long>* status_counts = nullptr;
};
void geodesic_distances(const Skeleton& s, const Rows& a, const Rows* b, const GeodesicOptions& options,
                        const GeodesicMatrixRun& how, const KernelRun& run);

// A measure without a kernel of its own (a registered one): its pair function
// on every pair, one task per column, each pair from its lexicographically smaller pose.
void pair_function_distances(const Skeleton& s, const Rows& a, const Rows* b, const MetricDefinition& def,
                             const MeasureSpec& spec, const KernelRun& run);

// The pose a pair's line starts from: the lexicographically smaller θ, so a
// pair's value does not depend on its order (exact symmetry, and cross equals
// pairwise bit for bit): the rule of evaluated_from_first (measures.hpp).
inline bool lex_less(const double* x, const double* y, int n) {
  for (int k = 0; k < n; ++k)
    if (x[k] != y[k]) return x[k] < y[k];
  return false;
}

}  // namespace posegeo::detail
