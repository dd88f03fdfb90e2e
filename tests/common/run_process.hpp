#pragma once
// Runs a shell command for a test and captures its exit code, stdout and stderr.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace posegeo::test {

struct ProcessResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Single-quotes an argument for /bin/sh.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline ProcessResult run(const std::string& command) {
  static int counter = 0;
  auto dir = std::filesystem::temp_directory_path();
  std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  auto out = dir / ("posegeo_test_out_" + tag), err = dir / ("posegeo_test_err_" + tag);
  std::string full = command + " >" + quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
  int status = std::system(full.c_str());
  ProcessResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// run(), and the peak resident memory of the command (ru_maxrss of the shell wait4() reaps,
// which includes the children it waited for), for limit tests.
struct MeasuredResult : ProcessResult {
  long peak_kib = -1;
};
inline MeasuredResult run_measured(const std::string& command) {
  static int counter = 0;
  auto dir = std::filesystem::temp_directory_path();
  std::string tag = std::to_string(::getpid()) + "_m" + std::to_string(counter++);
  auto out = dir / ("posegeo_test_out_" + tag), err = dir / ("posegeo_test_err_" + tag);
  const std::string full = command + " >" + quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
  MeasuredResult r;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage ru {};
  if (pid > 0 && ::wait4(pid, &status, 0, &ru) == pid) {
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.peak_kib = ru.ru_maxrss;
  }
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// The posegeo executable under test.
inline ProcessResult cli(const std::string& args) { return run(quote(POSEGEO_CLI) + " " + args); }

// Under AddressSanitizer (scripts/sanitize-tests) a process's resident memory is
// mostly shadow memory and quarantined blocks: peak-memory bounds are not checked there.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kPeakMemoryIsMeaningful = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kPeakMemoryIsMeaningful = false;
#else
inline constexpr bool kPeakMemoryIsMeaningful = true;
#endif
#else
inline constexpr bool kPeakMemoryIsMeaningful = true;
#endif

// How a process run by spawn() ended, and what it took.
struct Spawned {
  int exit_code = -1;    // -1 when killed by a signal
  int signal = 0;        // the signal that killed it, else 0
  std::string err;       // its stderr
  long max_rss_kib = 0;  // its peak resident memory (wait4's ru_maxrss)
  double seconds = 0;    // wall time
};

// Runs `command` under /bin/sh -c, the shell replaced by the command's last
// `exec`: stdout into a pipe whose reader has already gone when `broken_stdout`
// (any write fails at once), else /dev/null; stdin /dev/null; stderr captured.
// SIGPIPE and SIGXFSZ are the default in the child, as from a login shell.
inline Spawned spawn(const std::string& command, bool broken_stdout = false) {
  int out[2], err[2];
  if (::pipe(out) != 0 || ::pipe(err) != 0) return {};
  if (broken_stdout) ::close(out[0]);  // the reader is gone before the child starts
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGPIPE, SIG_DFL);
    ::signal(SIGXFSZ, SIG_DFL);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(broken_stdout ? out[1] : null, 1);
    ::dup2(err[1], 2);
    for (int fd : {out[1], err[0], err[1], null}) ::close(fd);
    if (!broken_stdout) ::close(out[0]);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  if (!broken_stdout) ::close(out[0]);
  ::close(out[1]);
  ::close(err[1]);
  Spawned r;
  char buf[4096];
  for (ssize_t n; (n = ::read(err[0], buf, sizeof buf)) != 0;)
    if (n > 0) r.err.append(buf, static_cast<std::size_t>(n));
    else if (errno != EINTR) break;
  ::close(err[0]);
  int status = 0;
  struct rusage ru {};
  while (::wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.max_rss_kib = ru.ru_maxrss;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

}  // namespace posegeo::test
