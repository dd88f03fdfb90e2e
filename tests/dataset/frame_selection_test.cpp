// FrameSelection: the one --frames/--fps/--stride rule, checked against
// hand-listed index sets and its refusals.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <limits>
#include <string>

#include "posegeo/core/error.hpp"
#include "posegeo/dataset/frame_selection.hpp"
#include "posegeo/core/threads.hpp"

namespace posegeo {
namespace {

std::vector<int> pick(const std::string& frames, long n, double src = 120, std::optional<double> fps = {},
                      std::optional<long> stride = {}) {
  FrameSelection s = frames.empty() ? FrameSelection{} : parse_frames(frames);
  set_rate(s, fps, stride);
  return s.apply(n, src, "m.amc");
}

TEST(FrameSelection, ListsRangesAndNegativeIndices) {
  EXPECT_EQ(pick("", 4), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(pick("0,10,20", 30), (std::vector<int>{0, 10, 20}));
  EXPECT_EQ(pick("-1,0,-2", 5), (std::vector<int>{4, 0, 3}));
  EXPECT_EQ(pick("2:5", 10), (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(pick("7:", 10), (std::vector<int>{7, 8, 9}));
  EXPECT_EQ(pick(":3", 10), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(pick("-3:", 10), (std::vector<int>{7, 8, 9}));
  EXPECT_EQ(pick("0:-8", 10), (std::vector<int>{0, 1}));
  EXPECT_EQ(pick("5:100000", 7), (std::vector<int>{5, 6}));  // B past the end is clipped
}

TEST(FrameSelection, RatesAndStrides) {
  EXPECT_EQ(pick("", 31, 120, 12.0), (std::vector<int>{0, 10, 20, 30}));
  EXPECT_EQ(pick("5:", 12, 120, {}, 3L), (std::vector<int>{5, 8, 11}));
  EXPECT_EQ(pick("", 3, 120, 120.0), (std::vector<int>{0, 1, 2}));
  // A stride that would overflow an int only keeps the first frame.
  EXPECT_EQ(pick("1:", 5, 120, {}, std::numeric_limits<long>::max()), (std::vector<int>{1}));
  EXPECT_EQ(pick("1:", 5, 120, 1e-3), (std::vector<int>{1}));  // the lowest rate posegeo accepts
  // Below it (limits.hpp) is a usage error, not a silent "every frame" or a crash.
  for (double bad : {5.6e-8, 4e-8, 1e-300, 9.99e-4, 1.1e6}) EXPECT_THROW(pick("1:", 5, 120, bad), UsageError) << bad;
}

TEST(FrameSelection, RequestsThatCannotBeMetAreUsageErrors) {
  EXPECT_THROW(pick("", 10, 120, 500.0), UsageError);           // above the source rate
  EXPECT_THROW(pick("10", 10), UsageError);                     // past the end
  EXPECT_THROW(pick("-11", 10), UsageError);
  EXPECT_THROW(pick("10:", 10), UsageError);                    // start past the end
  EXPECT_THROW(pick("0,1", 10, 120, 12.0), UsageError);         // a list takes no rate
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(pick("", 10, 120, bad), UsageError) << bad;
  EXPECT_THROW(pick("", 10, 120, {}, 0L), UsageError);
  EXPECT_THROW(pick("", 10, 120, 12.0, 2L), UsageError);
  for (const char* bad : {"", "a", "1,,2", "1:2:3", "1:x", "1.5", "1,2:3"}) EXPECT_THROW(parse_frames(bad), UsageError) << bad;
  // A 0-frame motion with no --frames selects nothing and is no error.
  EXPECT_TRUE(pick("", 0).empty());
}

TEST(ThreadCount, ArgumentThenEnvironmentThenCores) {
  EXPECT_EQ(thread_count(3), 3);
  EXPECT_THROW(thread_count(-1), UsageError);
  EXPECT_THROW(thread_count(kMaxThreads + 1), UsageError);
  const char* old = std::getenv("OMP_NUM_THREADS");
  const std::string saved = old ? old : "";
  ::setenv("OMP_NUM_THREADS", "5", 1);
  EXPECT_EQ(thread_count(0), 5);
  EXPECT_EQ(thread_count(2), 2);
  ::setenv("OMP_NUM_THREADS", "4,2", 1);
  EXPECT_EQ(thread_count(0), 4);
  ::setenv("OMP_NUM_THREADS", "junk", 1);
  EXPECT_GE(thread_count(0), 1);
  if (old) ::setenv("OMP_NUM_THREADS", saved.c_str(), 1);
  else ::unsetenv("OMP_NUM_THREADS");
}

// Under a process limit (ulimit -u 8, set in a child so the test process keeps
// its own), more threads than that are a UsageError, not libgomp's abort.
TEST(ThreadCount, MoreThanTheProcessLimitIsRefused) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    struct rlimit lim {8, 8};
    if (::setrlimit(RLIMIT_NPROC, &lim) != 0) ::_exit(10);
    int code = 0;
    try {
      thread_count(9);
      code = 11;
    } catch (const UsageError& e) {
      if (std::string(e.what()).find("process limit of 8") == std::string::npos) code = 12;
    }
    if (thread_count(8) != 8) code = 13;
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace posegeo
