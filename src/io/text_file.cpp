#include "posegeo/io/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "gzip.hpp"
#include "posegeo/error.hpp"

namespace posegeo {
namespace {

// Large enough for any motion file (CMU's largest AMC is ~10 MB), small enough
// that a gzip bomb cannot take the machine's memory.
constexpr std::size_t kMaxInflated = std::size_t{4} << 30;

std::string errno_text(int e) { return std::strerror(e); }

}  // namespace

std::string read_file(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, "cannot open: " + errno_text(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
    int e = S_ISDIR(st.st_mode) ? EISDIR : errno;
    ::close(fd);
    throw InputError(path, 0, "cannot read: " + errno_text(e));
  }
  std::string data;
  // Size from fstat is only a hint (pipes, /proc files): read until EOF.
  data.resize(S_ISREG(st.st_mode) && st.st_size > 0 ? static_cast<std::size_t>(st.st_size) + 1 : 1 << 16);
  std::size_t have = 0;
  for (;;) {
    if (have == data.size()) {
      if (data.size() >= kMaxInflated) {
        ::close(fd);
        throw InputError(path, 0, "file is too large");
      }
      data.resize(data.size() * 2);
    }
    ssize_t n = ::read(fd, data.data() + have, data.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      ::close(fd);
      throw InputError(path, 0, "cannot read: " + errno_text(e));
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  ::close(fd);
  data.resize(have);
  if (gz::is_gzip(data)) return gz::inflate(data, path, kMaxInflated);
  return data;
}

namespace {

// Writes `contents` to a fresh temporary beside `path`; returns its name.
std::string write_temporary(const std::string& path, const std::string& contents) {
  static std::atomic<unsigned long> counter{0};
  const auto stamp = static_cast<unsigned long>(std::chrono::steady_clock::now().time_since_epoch().count());
  // Unique among processes (pid), threads (counter) and reruns (time stamp).
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." +
                          std::to_string(counter.fetch_add(1)) + "." + std::to_string(stamp % 1000000007ul);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(path, 0, "cannot write: " + errno_text(errno));
  auto fail = [&](int e) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InputError(path, 0, "cannot write: " + errno_text(e));
  };
  std::size_t done = 0;
  while (done < contents.size()) {
    ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    throw InputError(path, 0, "cannot write: " + errno_text(e));
  }
  return tmp;
}

}  // namespace

void write_file_atomic(const std::string& path, const std::string& contents) {
  const std::string tmp = write_temporary(path, contents);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    throw InputError(path, 0, "cannot write: " + errno_text(e));
  }
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> tmps;
  try {
    for (const auto& [path, contents] : files) tmps.push_back(write_temporary(path, contents));
  } catch (...) {
    for (const std::string& t : tmps) ::unlink(t.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i)
    if (::rename(tmps[i].c_str(), files[i].first.c_str()) != 0) {
      int e = errno;
      for (std::size_t j = i; j < files.size(); ++j) ::unlink(tmps[j].c_str());
      throw InputError(files[i].first, 0, "cannot write: " + errno_text(e));
    }
}

}  // namespace posegeo
