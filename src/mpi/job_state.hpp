#pragma once
// The job's communicator and its agreement points (private to src/mpi).
#include <mpi.h>

#include <cstdint>
#include <exception>
#include <functional>
#include <string>

#include "posegeo/core/motion.hpp"

namespace posegeo::mpi::detail {

struct JobState {
  bool active = false;
  int rank = 0, size = 1;
  bool agreed_failure = false;  // an agreement has already ended the job with an error
};
JobState& job();

// Collective: every rank says whether it has failed (`mine` null: not). When any
// has, every rank throws the failure of the lowest failing rank: that rank its
// own exception, the others one of the same kind (InputError with its file, line
// and message; UsageError; bad_alloc; otherwise runtime_error with its text).
void agree(std::exception_ptr mine);

// Runs `f` on this rank, then agree()s on how it went.
void step(const std::function<void()>& f);

// Collective: throws InputError on every rank when any rank's `data` differs from
// rank 0's (every rank must have loaded the same poses: e.g. one node's copy of a
// file differs).
void check_same_everywhere(const Eigen::Ref<const RowMatrixXd>& rows, const std::string& what);

// MPI's text for an error code.
std::string error_text(int code);

// Broadcasts a string from rank `from`.
void broadcast(std::string& s, int from);

}  // namespace posegeo::mpi::detail
