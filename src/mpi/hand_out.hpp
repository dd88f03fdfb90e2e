#pragma once
// Tasks handed out to the ranks on demand (private to src/mpi): two counters in
// an RMA window on rank 0, the next task and the work done, updated with
// MPI_Fetch_and_op (atomic, passive target: rank 0 does not serve requests).
// A rank that is free takes the next task, so ranks whose tasks cost more (exact
// geodesics) take fewer; which rank computes a task never changes its result.
#include <mpi.h>

#include <cstdint>
#include <optional>

namespace posegeo::mpi::detail {

class HandOut {
 public:
  explicit HandOut(std::uint64_t tasks);  // collective
  ~HandOut();                             // collective
  HandOut(const HandOut&) = delete;
  HandOut& operator=(const HandOut&) = delete;

  // The next task for this rank; none when all are handed out or stop() was called.
  std::optional<std::uint64_t> next();
  // No more tasks for any rank (this rank failed: the others stop at their next task).
  void stop();
  // Adds this rank's finished work to the job's total; the total so far.
  void add_done(std::uint64_t work);
  std::uint64_t done();

 private:
  std::uint64_t fetch_add(int slot, std::uint64_t value, MPI_Op op);
  std::uint64_t tasks_;
  MPI_Win win_ = MPI_WIN_NULL;
  std::uint64_t* base_ = nullptr;
};

}  // namespace posegeo::mpi::detail
