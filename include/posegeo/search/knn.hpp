#pragma once
// Exact k-nearest-neighbour search and k-NN graphs under every pose measure,
// without forming the distance matrix.
//
// Each measure D has a Euclidean lower bound ‖φ(θ₁) − φ(θ₂)‖ ≤ D(θ₁, θ₂):
//   angle            φ = θ                 (the measure itself)
//   position         φ = F(θ)              (the measure itself)
//   geodesic-approx  φ = F(θ)              (triangle inequality over the N segments)
//   geodesic         φ = F(θ)              (a curve is at least as long as its chord)
//   spheres          φ = (l_b·u_b/‖u_b‖)_b (per bone, chord 2·l_b·sin(∠/2) ≤ arc l_b·∠)
// A float GEMM on the first principal axes of φ (a projection: still a lower
// bound) picks each query's candidates, which get their full bound and then D
// in increasing bound order, until the next bound exceeds the k-th best D found. The result is exact, and every distance is
// computed by the distance-matrix code (cross_distances, pairwise.hpp) on the
// same two poses, so it is the same bits as pairwise_distances on those rows.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "posegeo/measures/measures.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {
namespace detail {
struct KnnIndexAccess;
}


// The measure (MeasureSpec: metric, segments, limits, the geodesic's options,
// the same as a matrix takes) and the search's own settings.
struct KnnOptions : MeasureSpec {
  int k = 10;
  int threads = 0;      // 0 = all cores
  // Exclusions, for leave-one-out use. Database row j is never a neighbour of
  // query q when groups[j] == query_groups[q] and, with window ≥ 0, also
  // |frames[j] − query_frames[q]| ≤ window (window < 0: the whole group, e.g.
  // the query's own trial). Empty groups: no exclusion. For a k-NN graph
  // (no queries) query_groups/query_frames default to the database's own.
  std::vector<std::int64_t> groups, frames;              // per database row
  std::vector<std::int64_t> query_groups, query_frames;  // per query
  std::int64_t window = -1;
  // Called from the calling thread with (queries done, queries): first (0, all),
  // then at most every 0.1 s, last (all, all). An exception it throws stops the
  // search and reaches the caller.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct KnnResult {
  RowMatrixXi64 indices;  // queries × k, database row numbers
  RowMatrixXd distances;  // queries × k, ascending per row, ties by the smaller index
  std::size_t pairs_evaluated = 0;  // evaluations of the measure
  std::size_t pairs_total = 0;      // (query, database row) pairs brute force evaluates: queries·n (graph: n·(n − 1))
  // Metric::Geodesic: the status of every solve that was evaluated (GeodesicSummary::status), counted.
  std::map<std::string, long> geodesic_status_counts;
};

// A database prepared for many searches: its bound features and their principal
// axes, built once (O(n)); searches are then independent of one another. The index
// serves every metric with the same bound features as `metric` (position,
// geodesic-approx and geodesic share F). It keeps its own copy of the poses.
class KnnIndex {
 public:
  KnnIndex(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& database, Metric metric);
  ~KnnIndex();
  KnnIndex(KnnIndex&&) noexcept;
  KnnIndex& operator=(KnnIndex&&) noexcept;
  Eigen::Index rows() const;
  // As knn_search / knn_graph below; options.metric must share the index's bound features.
  KnnResult search(const Eigen::Ref<const RowMatrixXd>& queries, const KnnOptions& options) const;
  KnnResult graph(const KnnOptions& options) const;

 private:
  // Rows first… first + count − 1 of that graph (clipped to the database), the
  // same bits as those rows of graph(options): for splitting one graph over
  // processes (the MPI driver, src/mpi). pairs_total counts these rows' pairs.
  KnnResult graph(const KnnOptions& options, Eigen::Index first, Eigen::Index count) const;
  friend struct detail::KnnIndexAccess;  // the MPI driver's seam (src/search/knn_index_access.hpp)
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// k-NN graph: the queries are the database rows; a row is never its own neighbour.
KnnResult knn_graph(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& database, const KnnOptions& options = {});
// The k nearest database rows of every query row.
KnnResult knn_search(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& database,
                     const Eigen::Ref<const RowMatrixXd>& queries, const KnnOptions& options = {});

// Throws UsageError for poses of the wrong width or with non-finite angles, k < 1,
// k larger than the candidates a query has (database rows less exclusions),
// exclusion vectors of the wrong length, bad segments or threads < 0.

}  // namespace posegeo
