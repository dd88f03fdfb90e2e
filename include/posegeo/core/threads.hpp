#pragma once
// The one thread-count rule of posegeo (CLI, library, experiments, Python).

namespace posegeo {

// `requested` threads when it is positive; else $OMP_NUM_THREADS when it holds a
// positive number; else every core. Never more than kMaxThreads. Throws
// UsageError when `requested` is negative or above kMaxThreads.
int thread_count(int requested = 0);
inline constexpr int kMaxThreads = 1024;

}  // namespace posegeo
