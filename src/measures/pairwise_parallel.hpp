#pragma once
// The parallel loop of the pairwise kernels (private to src/measures).
//
// Work is a fixed list of tasks (tiles or columns of the output, independent of
// the thread count); threads take the next task from a shared counter. A task
// writes output entries no other task writes, and an entry's value depends only
// on its own pair, so the matrix is the same bits for any thread count and any
// order in which tasks run. Progress is reported by the master thread only,
// between tasks; an exception in a task (or in the callback) stops the others
// at their next task and is rethrown to the caller.
#include <omp.h>

#include "posegeo/core/threads.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <exception>
#include <functional>

namespace posegeo::detail {

using Progress = std::function<void(std::size_t, std::size_t)>;

// Output view: column-major, entry (r, c) at data[c·ld + r].
struct OutView {
  double* data = nullptr;
  std::ptrdiff_t ld = 0;
  double& operator()(std::ptrdiff_t r, std::ptrdiff_t c) const { return data[c * ld + r]; }
};

inline int resolve_threads(int threads) { return thread_count(threads); }  // the one rule (threads.hpp)

// Runs `task(t, workspace)` for t in [0, tasks); each returns the pairs it did.
// `make_workspace()` is called once per thread (O(threads) scratch memory).
template <class MakeWorkspace, class Task>
void run_tasks(std::size_t tasks, std::size_t total_pairs, int threads, const Progress& progress,
               MakeWorkspace&& make_workspace, Task&& task) {
  using clock = std::chrono::steady_clock;
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  if (progress) progress(0, total_pairs);
  const int nthreads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads),
                                                              std::max<std::size_t>(tasks, 1)));
#pragma omp parallel num_threads(nthreads)
  {
    try {
      auto workspace = make_workspace();
      const bool reporter = progress && omp_get_thread_num() == 0;
      auto last = clock::now();
      while (!stop.load(std::memory_order_relaxed)) {
        const std::size_t t = next.fetch_add(1, std::memory_order_relaxed);
        if (t >= tasks) break;
        const std::size_t pairs = task(t, workspace);
        const std::size_t now_done = done.fetch_add(pairs, std::memory_order_relaxed) + pairs;
        if (reporter) {
          const auto now = clock::now();
          if (now - last >= std::chrono::milliseconds(100)) {
            last = now;
            progress(now_done, total_pairs);
          }
        }
      }
    } catch (...) {
#pragma omp critical(posegeo_pairwise_error)
      if (!error) error = std::current_exception();
      stop.store(true, std::memory_order_relaxed);
    }
  }
  if (error) std::rethrow_exception(error);
  if (progress) progress(total_pairs, total_pairs);
}

}  // namespace posegeo::detail
