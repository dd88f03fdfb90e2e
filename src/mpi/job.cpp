// One job over all ranks (mpi_job.hpp): start and end of MPI, quiet ranks, and
// the agreement on failures.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <stdexcept>

#include "job_state.hpp"
#include "mpi_job.hpp"
#include "posegeo/core/error.hpp"

namespace posegeo::mpi {
namespace detail {

JobState& job() {
  static JobState s;
  return s;
}

std::string error_text(int code) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  if (MPI_Error_string(code, text, &len) != MPI_SUCCESS) return "MPI error " + std::to_string(code);
  return std::string(text, static_cast<std::size_t>(len));
}

void broadcast(std::string& s, int from) {
  unsigned long long size = s.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, from, MPI_COMM_WORLD);
  s.resize(size);
  // In pieces: MPI counts are int.
  for (std::size_t at = 0; at < size; at += std::size_t{1} << 30)
    MPI_Bcast(s.data() + at, static_cast<int>(std::min<std::size_t>(size - at, std::size_t{1} << 30)), MPI_CHAR,
              from, MPI_COMM_WORLD);
}

namespace {

// A failure as bytes: kind, then line, file and message (length-prefixed).
enum Kind : char { kInput = 'I', kUsage = 'U', kMemory = 'M', kOther = 'O' };

void put(std::string& out, const std::string& s) {
  const std::uint64_t n = s.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out += s;
}
std::string get(const std::string& in, std::size_t& at) {
  std::uint64_t n = 0;
  std::memcpy(&n, in.data() + at, sizeof n);
  at += sizeof n;
  std::string s = in.substr(at, n);
  at += n;
  return s;
}

std::string encode(const std::exception_ptr& e) {
  std::string out;
  auto fill = [&](Kind k, long line, const std::string& file, const std::string& message) {
    out += k;
    put(out, std::to_string(line));
    put(out, file);
    put(out, message);
  };
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    fill(kInput, x.line(), x.file(), x.message());
  } catch (const std::invalid_argument& x) {  // UsageError and the library's argument checks: exit 2
    fill(kUsage, 0, "", x.what());
  } catch (const std::bad_alloc&) {
    fill(kMemory, 0, "", "");
  } catch (const std::exception& x) {
    fill(kOther, 0, "", x.what());
  } catch (...) {
    fill(kOther, 0, "", "unknown exception");
  }
  return out;
}

[[noreturn]] void throw_decoded(const std::string& in) {
  std::size_t at = 1;
  const long line = std::stol(get(in, at));
  const std::string file = get(in, at), message = get(in, at);
  switch (in.at(0)) {
    case kInput: throw InputError(file, line, message);
    case kUsage: throw UsageError(message);
    case kMemory: throw std::bad_alloc();
    default: throw std::runtime_error(message);
  }
}

}  // namespace

void agree(std::exception_ptr mine) {
  JobState& j = job();
  if (!j.active) {
    if (mine) std::rethrow_exception(mine);
    return;
  }
  int me = mine ? j.rank : j.size, first = j.size;
  MPI_Allreduce(&me, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == j.size) return;
  j.agreed_failure = true;
  std::string what = j.rank == first ? encode(mine) : std::string();
  broadcast(what, first);
  if (j.rank == first) std::rethrow_exception(mine);
  throw_decoded(what);
}

void step(const std::function<void()>& f) {
  std::exception_ptr e;
  try {
    f();
  } catch (...) {
    e = std::current_exception();
  }
  agree(e);
}

void check_same_everywhere(const Eigen::Ref<const RowMatrixXd>& rows, const std::string& what) {
  // FNV-1a over the bytes, row by row, and the size: equal on every rank or not.
  std::uint64_t h = 1469598103934665603ull;
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    const auto* p = reinterpret_cast<const unsigned char*>(rows.row(r).data());
    for (std::size_t i = 0; i < static_cast<std::size_t>(rows.cols()) * sizeof(double); ++i)
      h = (h ^ p[i]) * 1099511628211ull;
  }
  std::uint64_t mine[2] = {h, static_cast<std::uint64_t>(rows.size())}, low[2], high[2];
  MPI_Allreduce(mine, low, 2, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(mine, high, 2, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  if (low[0] != high[0] || low[1] != high[1])
    throw InputError("the ranks loaded different " + what +
                     " (every rank reads the inputs itself: are the files the same on every node?)");
}

}  // namespace detail

bool launched() {
  // Open MPI's mpirun, PMIx launchers (srun, prterun), MPICH's Hydra.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

bool in_job() { return detail::job().active; }
int ranks() { return detail::job().size; }
bool root() { return detail::job().rank == 0; }

namespace {

// MPI from the start of the command to its end, on every path out of it.
struct Session {
  Session() {
    int provided = 0;
    // Only the thread that called MPI_Init_thread calls MPI (rank 0's progress
    // is reported from the OpenMP master thread, which is the calling thread).
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
      throw std::runtime_error("MPI_Init_thread failed");
    detail::JobState& j = detail::job();
    MPI_Comm_rank(MPI_COMM_WORLD, &j.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &j.size);
    j.active = true;
  }
  ~Session() {
    detail::job().active = false;
    MPI_Finalize();
  }
};

// Ranks other than 0 print nothing: their stdout and stderr go to /dev/null
// (what they would print, rank 0 prints; their failures reach rank 0 by agree()).
void quiet() {
  std::cout.flush();
  std::fflush(stdout);
  std::fflush(stderr);
  const int fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::dup2(fd, STDOUT_FILENO);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
}

}  // namespace

void run_job(const std::function<void()>& command) {
  if (!launched()) return command();
  Session session;
  if (!root()) quiet();
  try {
    command();
    // The last agreement: a failure after the last collective step (rank 0
    // writing the labels) ends every rank too.
    detail::agree(nullptr);
  } catch (...) {
    // A rank that failed outside a step joins the agreement the others wait at,
    // and then throws the agreed failure.
    if (!detail::job().agreed_failure) detail::agree(std::current_exception());
    throw;
  }
}

}  // namespace posegeo::mpi
