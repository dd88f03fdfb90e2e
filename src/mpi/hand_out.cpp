#include "hand_out.hpp"

#include <stdexcept>

#include "job_state.hpp"

namespace posegeo::mpi::detail {

HandOut::HandOut(std::uint64_t tasks) : tasks_(tasks) {
  const MPI_Aint bytes = job().rank == 0 ? 2 * sizeof(std::uint64_t) : 0;
  const int rc = MPI_Win_allocate(bytes, sizeof(std::uint64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &base_, &win_);
  if (rc != MPI_SUCCESS) throw std::runtime_error("MPI_Win_allocate: " + error_text(rc));
  if (job().rank == 0) base_[0] = base_[1] = 0;
  MPI_Barrier(MPI_COMM_WORLD);  // the counters are zero before anyone takes a task
  MPI_Win_lock_all(MPI_MODE_NOCHECK, win_);
}

HandOut::~HandOut() {
  MPI_Win_unlock_all(win_);
  MPI_Win_free(&win_);
}

std::uint64_t HandOut::fetch_add(int slot, std::uint64_t value, MPI_Op op) {
  std::uint64_t old = 0;
  MPI_Fetch_and_op(&value, &old, MPI_UINT64_T, 0, slot, op, win_);
  MPI_Win_flush(0, win_);
  return old;
}

std::optional<std::uint64_t> HandOut::next() {
  const std::uint64_t t = fetch_add(0, 1, MPI_SUM);
  if (t >= tasks_) return std::nullopt;
  return t;
}

// Only MPI_SUM and MPI_NO_OP touch the counters (the window's default
// accumulate_ops, same_op_no_op, allows no other mix): stopping adds `tasks`.
void HandOut::stop() { fetch_add(0, tasks_, MPI_SUM); }

void HandOut::add_done(std::uint64_t work) { fetch_add(1, work, MPI_SUM); }

std::uint64_t HandOut::done() { return fetch_add(1, 0, MPI_NO_OP); }

}  // namespace posegeo::mpi::detail
