#pragma once
// Runs a shell command for a test and captures its exit code, stdout and stderr.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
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

}  // namespace posegeo::test
