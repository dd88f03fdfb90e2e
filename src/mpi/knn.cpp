// The k-NN graph or search over all ranks (mpi_job.hpp).
//
// Every rank builds the same index over the whole database (its bound features
// and kd-tree: no all-to-all of features is needed); slices of the queries are
// handed out on demand (an exact-geodesic query costs what its candidates cost),
// each searched with the rank's threads (KnnIndex::graph over a row range, or
// KnnIndex::search on the slice: the same bits as the whole run, knn_test.cpp);
// the rows are then gathered on rank 0 in query order (n·k·16 bytes in all).
#include <algorithm>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "hand_out.hpp"
#include "job_state.hpp"
#include "mpi_job.hpp"
#include "posegeo/core/threads.hpp"
#include "search/knn_index_access.hpp"

namespace posegeo::mpi {
namespace {

// Slices: about 16 per rank, each at least 4 dense-stage batches (64 queries)
// per thread, so that a slice keeps the rank's threads busy.
std::size_t slice_size(std::size_t queries, int ranks, int threads) {
  const std::size_t even = (queries + 16 * ranks - 1) / (16 * static_cast<std::size_t>(ranks));
  return std::max<std::size_t>({even, 256 * static_cast<std::size_t>(std::max(threads, 1)), 1});
}

// Gathers every rank's variable-length vector of T on rank 0, rank by rank.
template <class T>
std::vector<T> gather(const std::vector<T>& mine, MPI_Datatype type) {
  const int size = detail::job().size;
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(size), at(size);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < size; ++r) {
    at[r] = total;
    total += counts[r];
  }
  std::vector<T> all(detail::job().rank == 0 ? static_cast<std::size_t>(total) : 0);
  MPI_Gatherv(mine.data(), count, type, all.data(), counts.data(), at.data(), type, 0, MPI_COMM_WORLD);
  return all;
}

}  // namespace

KnnResult knn(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& database, const RowMatrixXd* queries,
              const KnnOptions& o) {
  using detail::job;
  detail::agree(nullptr);
  detail::check_same_everywhere(database, "database poses");
  if (queries) detail::check_same_everywhere(*queries, "queries");
  const bool graph = queries == nullptr;
  const std::size_t n = static_cast<std::size_t>(database.rows());
  const std::size_t nq = graph ? n : static_cast<std::size_t>(queries->rows());

  std::optional<KnnIndex> index;
  detail::step([&] { index.emplace(s, database, o.metric); });
  const std::size_t slice = slice_size(nq, job().size, thread_count(o.threads));
  const std::size_t tasks = (nq + slice - 1) / slice;

  std::vector<std::int64_t> mine_tasks, mine_idx;
  std::vector<double> mine_dist;
  unsigned long long evaluated = 0;
  KnnResult r;
  {
    detail::HandOut hand_out(tasks);
    const bool report = job().rank == 0 && o.progress;
    if (report) o.progress(0, nq);
    detail::step([&] {
      try {
        KnnOptions so = o;
        std::uint64_t before = 0;
        so.progress = [&](std::size_t done, std::size_t) {
          if (job().rank == 0) {
            if (done == 0) before = hand_out.done();
            if (report) o.progress(std::min<std::size_t>(before + done, nq), nq);
          }
        };
        while (const auto t = hand_out.next()) {
          const std::size_t q0 = *t * slice, len = std::min(slice, nq - q0);
          KnnResult part;
          if (graph) {
            part = posegeo::detail::KnnIndexAccess::graph_rows(*index, so, static_cast<Eigen::Index>(q0), static_cast<Eigen::Index>(len));
          } else {
            KnnOptions qo = so;
            auto cut = [&](std::vector<std::int64_t>& v) {
              if (!v.empty()) v = std::vector<std::int64_t>(v.begin() + q0, v.begin() + q0 + len);
            };
            cut(qo.query_groups);
            cut(qo.query_frames);
            part = index->search(queries->middleRows(static_cast<Eigen::Index>(q0), static_cast<Eigen::Index>(len)),
                                 qo);
          }
          mine_tasks.push_back(static_cast<std::int64_t>(*t));
          mine_idx.insert(mine_idx.end(), part.indices.data(), part.indices.data() + part.indices.size());
          mine_dist.insert(mine_dist.end(), part.distances.data(), part.distances.data() + part.distances.size());
          evaluated += part.pairs_evaluated;
          hand_out.add_done(len);
        }
      } catch (...) {
        hand_out.stop();
        throw;
      }
    });
    if (report) o.progress(nq, nq);
  }

  // Every rank's slices, in rank order, on rank 0; each slice's rows go to their place.
  const std::vector<std::int64_t> all_tasks = gather(mine_tasks, MPI_INT64_T);
  const std::vector<std::int64_t> all_idx = gather(mine_idx, MPI_INT64_T);
  const std::vector<double> all_dist = gather(mine_dist, MPI_DOUBLE);
  const auto k = static_cast<std::size_t>(o.k);
  r.indices.setZero(static_cast<Eigen::Index>(nq), o.k);
  r.distances.setZero(static_cast<Eigen::Index>(nq), o.k);
  std::size_t at = 0;
  for (const std::int64_t t : all_tasks) {
    const std::size_t q0 = static_cast<std::size_t>(t) * slice, len = std::min(slice, nq - q0);
    std::copy_n(all_idx.begin() + static_cast<std::ptrdiff_t>(at), len * k, r.indices.data() + q0 * k);
    std::copy_n(all_dist.begin() + static_cast<std::ptrdiff_t>(at), len * k, r.distances.data() + q0 * k);
    at += len * k;
  }
  unsigned long long sum = 0;
  MPI_Allreduce(&evaluated, &sum, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  r.pairs_evaluated = sum;
  r.pairs_total = graph ? n * (n - (n > 0)) : nq * n;
  return r;
}

}  // namespace posegeo::mpi
