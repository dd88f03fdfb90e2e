#pragma once
// The CLI's branch points for a run under mpirun (POSEGEO_MPI builds: src/mpi).
// Without POSEGEO_MPI, or without an MPI launcher, everything here is one process.
#include <functional>
#include <stdexcept>
#include <string>

#include "posegeo/search/knn.hpp"
#include "posegeo/measures/pairwise.hpp"
#ifdef POSEGEO_MPI
#include "mpi_job.hpp"
#endif

namespace posegeo::cli {

// Runs a command as one job of all ranks (or just runs it).
inline void as_job(const std::function<void()>& command) {
#ifdef POSEGEO_MPI
  mpi::run_job(command);
#else
  command();
#endif
}

// Inside a job: true, and its size; otherwise false and 1.
inline bool in_job() {
#ifdef POSEGEO_MPI
  return mpi::in_job();
#else
  return false;
#endif
}
inline int ranks() {
#ifdef POSEGEO_MPI
  return mpi::ranks();
#else
  return 1;
#endif
}
// This process writes the outputs that are written whole (labels, k-NN files).
inline bool writes_outputs() {
#ifdef POSEGEO_MPI
  return mpi::root();
#else
  return true;
#endif
}

// In a job only (collective): the matrix written to `path` by all ranks
// (mpi::write_pairwise_npy; returns the compute seconds), and the k-NN result
// computed by all ranks, whole on every rank (mpi::knn).
inline double job_pairwise_npy(const Skeleton& s, const RowMatrixXd& thetas, const PairwiseOptions& o,
                               const std::string& path) {
#ifdef POSEGEO_MPI
  return mpi::write_pairwise_npy(s, thetas, o, path);
#else
  throw std::logic_error("not in an MPI job");
#endif
}
inline KnnResult job_knn(const Skeleton& s, const RowMatrixXd& database, const RowMatrixXd* queries,
                         const KnnOptions& o) {
#ifdef POSEGEO_MPI
  return mpi::knn(s, database, queries, o);
#else
  throw std::logic_error("not in an MPI job");
#endif
}

}  // namespace posegeo::cli
