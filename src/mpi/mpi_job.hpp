#pragma once
// posegeo under mpirun (POSEGEO_MPI builds): `matrix` and `knn` as one job over
// all ranks, with the same output bytes as one process. Private to the CLI; no
// MPI type appears here.
//
// Every rank loads the inputs itself; the work is split into tasks (blocks of
// the matrix's upper triangle, slices of the k-NN queries) handed out on demand
// from a counter on rank 0 (passive-target RMA), each task computed with the
// rank's threads by the library's own kernels (pairwise_block_into,
// KnnIndex::graph/search), so a value is the same bits whichever rank computes it.
//
// Failures: ranks agree at fixed points (after loading, after computing, after
// writing, after publishing); a failure on any rank makes every rank throw the
// failure of the lowest failing rank (same type, file, line and message: the same
// exit code), and rank 0 prints it. Ranks other than 0 print nothing.
#include <Eigen/Core>
#include <functional>
#include <string>

#include "posegeo/search/knn.hpp"
#include "measures/pairwise_blocks.hpp"  // (private: the block seam)
#include "posegeo/measures/pairwise.hpp"

namespace posegeo::mpi {

// True when this process was started by an MPI launcher (mpirun, mpiexec, srun:
// their environment says so). Without one, nothing here initialises MPI.
bool launched();

// Runs `command` as one job of all ranks when launched(), else just runs it.
void run_job(const std::function<void()>& command);

// Inside run_job under MPI: true, and the job's size; otherwise false and 1.
bool in_job();
int ranks();
bool root();  // rank 0, or not in a job: this process writes the outputs that are not MPI-IO

// Collective: pairwise_distances(s, thetas, o) written to `path` as write_npy
// writes it (npy_header, then the rows), with MPI-IO: each rank writes its blocks'
// rows at their offsets into a temporary beside `path`, which rank 0 renames to
// `path` once every rank has written. o.progress is called on rank 0 with the
// whole job's pairs. Returns the seconds until every rank had computed its blocks.
double write_pairwise_npy(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas, const PairwiseOptions& o,
                          const std::string& path);

// Collective: knn_graph(s, database, o) (queries == nullptr) or knn_search(s,
// database, *queries, o), the queries split over the ranks; rank 0 returns the
// whole result (pairs_evaluated summed over the ranks), the other ranks one of the
// same shape filled with zeros (they write and print nothing). o.progress as above.
KnnResult knn(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& database, const RowMatrixXd* queries,
              const KnnOptions& o);

}  // namespace posegeo::mpi
