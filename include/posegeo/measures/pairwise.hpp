#pragma once
// Distance matrices over many poses, multi-threaded, the same bits for any
// thread count.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "posegeo/measures/geodesic.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {

// The measure (MeasureSpec: metric, segments, limits, the geodesic's options)
// and how to compute its matrix.
struct PairwiseOptions : MeasureSpec {
  int threads = 0;      // thread_count(threads) (threads.hpp): 0 = $OMP_NUM_THREADS, else all cores
  // Metric::Geodesic, opt-in (default off: every entry is distance()'s bits):
  // each 16 × 16 tile of the output is one task solved row by row from the
  // row's pose, pair (r, c) started from the curve of pair (r, c − 1) moved to
  // the new end, θₙ + (n/N)(θ_c − θ_{c−1}), or of pair (r − 1, c) moved to the
  // new start, whichever has the lower E (geodesic_from): rows and columns of
  // consecutive frames then take about half the steps. A warm start may end in
  // another local minimum of E than the line does, so entries differ from
  // distance()'s (docs/limits.md gives the measured differences); still the
  // same bits for any thread count. Not with PairDistances or
  // pairwise_block_into (UsageError).
  bool geodesic_warm_start = false;
  // Metric::Geodesic: when set, receives the count of each solve's status
  // (GeodesicSummary::status) over the matrix, every distinct pair once.
  std::map<std::string, long>* geodesic_status_counts = nullptr;
  // Called now and then from one thread with (pairs done, pairs in all): from the
  // calling thread, first (0, all), then at most every 0.1 s between blocks of
  // work, last (all, all). An exception it throws stops the computation and
  // reaches the caller.
  std::function<void(std::size_t, std::size_t)> progress;
};

// Every entry is computed by the same instructions whichever thread computes
// it, so the matrices are the same bits for any thread count; each pair is
// evaluated from its lexicographically smaller pose, so d(a, b) = d(b, a)
// exactly and cross_distances(X, X) equals pairwise_distances(X) bit for bit.
// The results agree with the single-pair measures (measures.hpp) to rounding.
// Throws UsageError when a pose does not have s.dofs angles or has a non-finite
// one, when segments is out of range (geodesic-approx, geodesic) or threads < 0.

// Symmetric n × n matrix of the measure between the rows of `thetas` (n × dofs), zero diagonal.
Eigen::MatrixXd pairwise_distances(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas,
                                   const PairwiseOptions& options = {});
// na × nb matrix between the rows of `a` and of `b`.
Eigen::MatrixXd cross_distances(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& a,
                                const Eigen::Ref<const RowMatrixXd>& b, const PairwiseOptions& options = {});

// The same, written into a caller's matrix (n × n, na × nb; e.g. one reused
// across calls: a fresh n × n matrix costs page faults that can exceed the
// computation). Every entry of `out` is written.
void pairwise_distances_into(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas,
                             Eigen::Ref<Eigen::MatrixXd> out, const PairwiseOptions& options = {});
void cross_distances_into(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& a,
                          const Eigen::Ref<const RowMatrixXd>& b, Eigen::Ref<Eigen::MatrixXd> out,
                          const PairwiseOptions& options = {});

// Distances of chosen pairs (row i of `a`, row j of `b`), each the same bits as
// entry (i, j) of cross_distances(a, b) — and of pairwise_distances where a and b
// are the same rows — for callers that evaluate a few pairs at a time (k-NN
// search): the per-pose tables are built once, so a pair costs what it costs in
// the matrix. Keeps views of `a` and `b`: they must outlive it. Arguments are
// checked as cross_distances checks them (options.threads is not used).
class PairDistances {
 public:
  PairDistances(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& a, const Eigen::Ref<const RowMatrixXd>& b,
                const PairwiseOptions& options);
  // The same a and options as `base` (its tables of a shared, not rebuilt), another b.
  PairDistances(const PairDistances& base, const Eigen::Ref<const RowMatrixXd>& b);
  ~PairDistances();
  // out[i] = d(a_{rows[i]}, b_col), i < m; one thread; may be called from several threads at once.
  // Metric::Geodesic: `status_counts`, if given, counts each solve's status.
  void evaluate(const std::int64_t* rows, std::size_t m, std::int64_t col, double* out,
                std::map<std::string, long>* status_counts = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace posegeo
