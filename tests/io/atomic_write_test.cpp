// Output safety (conventions.md: "a command that writes a file writes it whole or
// not at all"): write_file_atomic and write_npy, failing and SIGKILLed at many
// moments, and the CLI's `matrix --out` killed mid-run. After any of these the
// target holds exactly its old bytes or exactly the complete new ones; the only
// other files allowed beside it are temporaries named PATH.tmp.PID.N.STAMP
// (output_files.cpp), left by a process killed before its rename.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "posegeo/core/error.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/text_file.hpp"
#include "run_process.hpp"

namespace fs = std::filesystem;

namespace posegeo {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("atomic_write_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// Two files with the same bytes (chunked: the files here are ~100 MB).
bool same_bytes(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::file_size(a, ec) != fs::file_size(b, ec) || ec) return false;
  std::ifstream x(a, std::ios::binary), y(b, std::ios::binary);
  std::vector<char> bx(1 << 20), by(1 << 20);
  while (x && y) {
    x.read(bx.data(), static_cast<std::streamsize>(bx.size()));
    y.read(by.data(), static_cast<std::streamsize>(by.size()));
    if (x.gcount() != y.gcount() || std::memcmp(bx.data(), by.data(), static_cast<std::size_t>(x.gcount())) != 0)
      return false;
  }
  return x.eof() && y.eof();
}

// The temporaries OutputFiles makes for `target`: TARGET.tmp.PID.N.STAMP.
bool is_temporary_of(const std::string& name, const std::string& target) {
  static const std::regex tail(R"(\.tmp\.[0-9]+\.[0-9]+\.[0-9]+)");
  return name.size() > target.size() && name.compare(0, target.size(), target) == 0 &&
         std::regex_match(name.substr(target.size()), tail);
}

// Every entry of `dir` but `keep` must be a temporary of `target`; removes them.
void expect_only_temporaries(const fs::path& dir, const std::vector<std::string>& keep, const std::string& target) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::find(keep.begin(), keep.end(), name) != keep.end()) continue;
    EXPECT_TRUE(is_temporary_of(name, target)) << "stray file " << e.path();
    fs::remove(e.path());
  }
}

// Runs a writer in a child process, so that it can be made to fail
// (RLIMIT_FSIZE) or be killed. Exit code 0 = wrote, 10 = InputError naming the
// path, 11 = InputError naming something else, 12 = another exception. With
// `timing`, the child writes one byte to it just before the write starts and
// the write's duration (a double, seconds) once it returns.
pid_t spawn_writer(const std::function<void()>& write, const std::string& path, rlim_t size_limit = RLIM_INFINITY,
                   int timing = -1) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::signal(SIGXFSZ, SIG_IGN);  // past the limit write() fails with EFBIG instead
  if (size_limit != RLIM_INFINITY) {
    rlimit lim{size_limit, size_limit};
    ::setrlimit(RLIMIT_FSIZE, &lim);
  }
  try {
    if (timing >= 0 && ::write(timing, "s", 1) != 1) _exit(13);
    const auto t0 = std::chrono::steady_clock::now();
    write();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (timing >= 0 && ::write(timing, &seconds, sizeof seconds) != sizeof seconds) _exit(13);
  } catch (const InputError& e) {
    _exit(e.file() == path && std::string(e.what()).find(path) != std::string::npos ? 10 : 11);
  } catch (...) {
    _exit(12);
  }
  _exit(0);
}

// A writer child with a pipe back: waits until it is about to write.
struct TimedChild {
  pid_t pid = -1;
  int fd = -1;
};

TimedChild start_timed(const std::function<void()>& write, const std::string& path) {
  int p[2];
  if (::pipe(p) != 0) return {};
  const pid_t pid = spawn_writer(write, path, RLIM_INFINITY, p[1]);
  ::close(p[1]);
  char c = 0;
  while (::read(p[0], &c, 1) < 0 && errno == EINTR) {
  }
  return {pid, p[0]};
}

int wait_status(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// Text whose every 4 KB block differs (a block number in it), so a misplaced or
// missing block shows.
std::string big_text(std::size_t bytes) {
  std::string s;
  s.reserve(bytes + 4096);
  std::string block(4096, ' ');
  for (std::size_t i = 0; i < block.size(); ++i) block[i] = static_cast<char>('a' + (i * 7919) % 26);
  for (std::size_t n = 0; s.size() < bytes; ++n) {
    const std::string tag = std::to_string(n);
    block.replace(0, tag.size(), tag);
    s += block;
  }
  s.resize(bytes);
  return s;
}

RowMatrix big_matrix(int n) {
  RowMatrix m(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) m(r, c) = r * 1e-3 - c + 0.25;
  return m;
}

// ---------------------------------------------------------------------------
// (1) A failing write throws InputError naming the path and leaves an existing
// file byte-identical.

struct Writer {
  const char* name;
  std::function<void(const std::string&)> write;  // writes a ~1 MB output to the path
};

std::vector<Writer> writers() {
  return {{"write_file_atomic", [](const std::string& p) { write_file_atomic(p, big_text(1 << 20)); }},
          {"write_npy", [](const std::string& p) { write_npy(p, big_matrix(400)); }}};
}

TEST(AtomicWrite, FailuresNameThePathAndKeepTheOldFile) {
  for (const Writer& w : writers()) {
    SCOPED_TRACE(w.name);
    const fs::path d = fresh_dir(std::string("fail_") + w.name);
    const std::string old_bytes = "old contents\n";

    // A missing folder, and a "folder" that is a regular file.
    for (const fs::path& p : {d / "missing" / "x.npy", d / "file" / "x.npy"}) {
      spit(d / "file", old_bytes);
      try {
        w.write(p.string());
        ADD_FAILURE() << "no error writing " << p;
      } catch (const InputError& e) {
        EXPECT_EQ(e.file(), p.string());
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      }
      EXPECT_EQ(slurp(d / "file"), old_bytes);
    }

    // The path is a folder: it stays a folder with its content.
    fs::create_directories(d / "sub");
    spit(d / "sub" / "keep", old_bytes);
    try {
      w.write((d / "sub").string());
      ADD_FAILURE() << "no error writing over a folder";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), (d / "sub").string());
    }
    EXPECT_TRUE(fs::is_directory(d / "sub"));
    EXPECT_EQ(slurp(d / "sub" / "keep"), old_bytes);

    // The disk "fills up" half way (file size limit): old file whole, no temporary left.
    const fs::path target = d / "out.bin";
    spit(target, old_bytes);
    const int st = wait_status(spawn_writer([&] { w.write(target.string()); }, target.string(), 64 * 1024));
    ASSERT_TRUE(WIFEXITED(st));
    EXPECT_EQ(WEXITSTATUS(st), 10) << "expected InputError naming " << target;
    EXPECT_EQ(slurp(target), old_bytes);

    // An unwritable folder (root ignores permissions, so only checked as a user).
    if (::geteuid() != 0) {
      fs::create_directories(d / "ro");
      spit(d / "ro" / "x", old_bytes);
      ::chmod((d / "ro").c_str(), 0555);
      try {
        w.write((d / "ro" / "x").string());
        ADD_FAILURE() << "no error writing into a read-only folder";
      } catch (const InputError& e) {
        EXPECT_EQ(e.file(), (d / "ro" / "x").string());
      }
      ::chmod((d / "ro").c_str(), 0755);
      EXPECT_EQ(slurp(d / "ro" / "x"), old_bytes);
    }

    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    std::vector<std::string> expected{"file", "out.bin", "sub"};
    if (::geteuid() != 0) expected = {"file", "out.bin", "ro", "sub"};
    EXPECT_EQ(names, expected) << "a failed write left a temporary";
    fs::remove_all(d);
  }
}

// ---------------------------------------------------------------------------
// (2) SIGKILL at many moments while a child writes ~64 MB over an existing file.
// The content is made before the fork, so the child spends its time writing.

void kill_at_many_moments(const char* name, const std::function<void(const std::string&)>& write) {
  const fs::path d = fresh_dir(std::string("kill_") + name);
  const fs::path target = d / "out.npy", reference = d / "reference.npy";
  const std::string old_bytes = "the old file\n";

  // The complete new content, and how long the write itself takes here.
  TimedChild ref = start_timed([&] { write(reference.string()); }, reference.string());
  ASSERT_GT(ref.pid, 0);
  double full = 0;
  const bool timed = ::read(ref.fd, &full, sizeof full) == sizeof full;
  ::close(ref.fd);
  int st = wait_status(ref.pid);
  ASSERT_TRUE(timed && WIFEXITED(st) && WEXITSTATUS(st) == 0);
  ASSERT_GT(fs::file_size(reference), 30u << 20);

  // Kill right as the write starts, after a few ms, then at fractions of the
  // write (building the bytes, write() calls, close, rename) and just after it.
  std::vector<double> delays{0.0, 0.003};
  for (double f : {0.1, 0.3, 0.5, 0.7, 0.85, 0.95, 1.0, 1.2}) delays.push_back(f * full);
  int olds = 0, mid = 0, news = 0;
  for (double delay : delays) {
    SCOPED_TRACE("kill after " + std::to_string(delay) + " s of " + std::to_string(full) + " s");
    spit(target, old_bytes);
    const TimedChild child = start_timed([&] { write(target.string()); }, target.string());
    ASSERT_GT(child.pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(child.pid, SIGKILL);
    st = wait_status(child.pid);
    ::close(child.fd);
    ASSERT_TRUE((WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) || (WIFEXITED(st) && WEXITSTATUS(st) == 0));
    bool temporary = false;  // a temporary left behind: the kill hit the write itself
    for (const auto& e : fs::directory_iterator(d))
      temporary |= is_temporary_of(e.path().filename().string(), "out.npy");
    if (fs::file_size(target) == old_bytes.size() && slurp(target) == old_bytes) {
      ++(temporary ? mid : olds);
    } else {
      EXPECT_TRUE(same_bytes(target, reference)) << "the target is neither the old file nor the whole new one ("
                                                 << fs::file_size(target) << " bytes)";
      ++news;
    }
    expect_only_temporaries(d, {"out.npy", "reference.npy"}, "out.npy");
  }
  // A write that is not killed completes.
  spit(target, old_bytes);
  st = wait_status(spawn_writer([&] { write(target.string()); }, target.string()));
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  EXPECT_TRUE(same_bytes(target, reference));
  expect_only_temporaries(d, {"out.npy", "reference.npy"}, "out.npy");
  std::printf("[ %s ] of %zu kills: %d before the write, %d during it (old file + temporary), %d after the rename"
              " (write %.3f s)\n",
              name, delays.size(), olds, mid, news, full);
  fs::remove_all(d);
}

TEST(AtomicWrite, KilledWriteFileAtomicLeavesOldOrWholeNew) {
  const std::string text = big_text(64u << 20);
  kill_at_many_moments("write_file_atomic", [&](const std::string& p) { write_file_atomic(p, text); });
}

TEST(AtomicWrite, KilledWriteNpyLeavesOldOrWholeNew) {
  const RowMatrix m = big_matrix(2900);  // float64: 67 MB
  kill_at_many_moments("write_npy", [&](const std::string& p) { write_npy(p, m); });
}

TEST(AtomicWrite, TemporaryNamePattern) {
  EXPECT_TRUE(is_temporary_of("D.npy.tmp.123.0.456", "D.npy"));
  EXPECT_FALSE(is_temporary_of("D.npy", "D.npy"));
  EXPECT_FALSE(is_temporary_of("D.npy.tmp", "D.npy"));
  EXPECT_FALSE(is_temporary_of("E.npy.tmp.1.2.3", "D.npy"));
}

// ---------------------------------------------------------------------------
// (3) `posegeo matrix ... --out existing.npy` SIGKILLed mid-run.

// An AMC of `frames` frames on tests/data/mini.asf (bones a: 3 dofs, b: 2, c: 1, e: 3).
std::string mini_amc(int frames) {
  std::string s = ":FULLY-SPECIFIED\n:DEGREES\n";
  char buf[256];
  for (int f = 1; f <= frames; ++f) {
    const double x = 0.01 * f;
    std::snprintf(buf, sizeof buf, "%d\nroot 0 0 0 0 0 0\na %.6f %.6f %.6f\nb %.6f %.6f\nc %.6f\ne %.6f %.6f %.6f\n", f,
                  10 * std::sin(x), 5 * std::cos(x), x, 3 * std::sin(2 * x), -x, 20 * std::cos(3 * x), x, -x,
                  std::sin(x));
    s += buf;
  }
  return s;
}

TEST(AtomicWrite, KilledCliMatrixKeepsTheExistingOutput) {
  ASSERT_TRUE(fs::exists(POSEGEO_CLI)) << "the CLI is not built: " << POSEGEO_CLI;
  const fs::path d = fresh_dir("cli");
  spit(d / "long.amc", mini_amc(3000));  // n = 3000: a 72 MB matrix
  const std::string old_bytes = "existing output, not a matrix\n";
  const fs::path out = d / "existing.npy";
  const std::string cmd = test::quote(POSEGEO_CLI) + " matrix --asf " +
                          test::quote(std::string(POSEGEO_TEST_DATA) + "/mini.asf") + " " +
                          test::quote((d / "long.amc").string()) + " --metric angle --threads 2 --out " +
                          test::quote(out.string());

  auto start = [&] {
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::setpgid(0, 0);
      std::freopen("/dev/null", "w", stdout);
      std::freopen("/dev/null", "w", stderr);
      ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    return pid;
  };

  // One whole run: how long it takes, and the complete output.
  spit(out, old_bytes);
  auto t0 = std::chrono::steady_clock::now();
  int st = wait_status(start());
  const double full = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
  fs::copy_file(out, d / "reference.npy");
  ASSERT_EQ(fs::file_size(out), 128u + 3000u * 3000u * 8u);

  int olds = 0, news = 0;
  for (double f : {0.02, 0.1, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99}) {
    SCOPED_TRACE("kill after " + std::to_string(f * full) + " s of " + std::to_string(full) + " s");
    spit(out, old_bytes);
    const pid_t pid = start();
    std::this_thread::sleep_for(std::chrono::duration<double>(f * full));
    ::kill(-pid, SIGKILL);
    ::kill(pid, SIGKILL);
    st = wait_status(pid);
    ASSERT_TRUE((WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) || (WIFEXITED(st) && WEXITSTATUS(st) == 0));
    if (fs::file_size(out) == old_bytes.size() && slurp(out) == old_bytes) {
      ++olds;
    } else {
      EXPECT_TRUE(same_bytes(out, d / "reference.npy")) << "existing.npy is neither the old file nor the whole matrix";
      ++news;
    }
    expect_only_temporaries(d, {"existing.npy", "reference.npy", "long.amc"}, "existing.npy");
  }
  EXPECT_GT(olds, 0) << "no kill landed before the end of the run";
  std::printf("[ cli matrix ] %d kills left the old file, %d the whole new one (full run %.3f s)\n", olds, news, full);
  fs::remove_all(d);
}

}  // namespace
}  // namespace posegeo
