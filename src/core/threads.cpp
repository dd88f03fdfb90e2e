#include "posegeo/core/threads.hpp"

#include <sys/resource.h>

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "posegeo/core/error.hpp"

namespace posegeo {

int thread_count(int requested) {
  if (requested < 0) throw UsageError("--threads must be 0 (all cores) or a positive number");
  if (requested > kMaxThreads)
    throw UsageError("--threads " + std::to_string(requested) + " is more than posegeo's limit of " +
                     std::to_string(kMaxThreads));
  // Threads count against the user's process limit (ulimit -u): past it libgomp
  // aborts with its own text mid-run, so say so here instead. (Other processes of
  // the user count too: this catches what surely fails, not all that may.)
  struct rlimit nproc {};
  if (requested > 0 && ::getrlimit(RLIMIT_NPROC, &nproc) == 0 && nproc.rlim_cur != RLIM_INFINITY &&
      static_cast<rlim_t>(requested) > nproc.rlim_cur)
    throw UsageError("--threads " + std::to_string(requested) + " is more than this user's process limit of " +
                     std::to_string(nproc.rlim_cur) + " (ulimit -u)");
  if (requested > 0) return requested;
  if (const char* env = std::getenv("OMP_NUM_THREADS")) {
    // OpenMP allows a list ("4,2"): its first entry is the outer level's count.
    int n = 0;
    const char* end = env + std::strlen(env);
    auto [p, ec] = std::from_chars(env, end, n);
    if (ec == std::errc() && n > 0 && (p == end || *p == ',')) return std::min(n, kMaxThreads);
  }
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(std::min<unsigned>(n, kMaxThreads));
}

}  // namespace posegeo
