#include "posegeo/io/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "gzip.hpp"
#include "text_scan.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/output_files.hpp"
#include "posegeo/core/limits.hpp"

namespace posegeo {
namespace {

// Large enough for any motion file (CMU's largest AMC is ~10 MB), small enough
// that a gzip bomb cannot take the machine's memory.
constexpr std::size_t kMaxInflated = std::size_t{4} << 30;

std::string errno_text(int e) { return std::strerror(e); }

}  // namespace

namespace {

// The one reader. What it holds counts against memory_limit() as it grows (old and
// new buffer while one is copied), so an input that never ends (/dev/zero, a FIFO
// fed by `yes`) stops at the limit; with `text`, every piece is checked for
// binary bytes as it arrives (gzip data once inflated), so /dev/zero stops at once.
std::string read_whole(const std::string& path, bool text) {
  struct Fd {
    int fd;
    ~Fd() { ::close(fd); }
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, "cannot open: " + errno_text(errno));
  const Fd closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode))
    throw InputError(path, 0, "cannot read: " + errno_text(S_ISDIR(st.st_mode) ? EISDIR : errno));
  std::string data;
  // Size from fstat is only a hint (pipes, /proc files): read until EOF.
  const std::size_t first =
      S_ISREG(st.st_mode) && st.st_size > 0 ? static_cast<std::size_t>(st.st_size) + 1 : std::size_t{1} << 16;
  check_memory(static_cast<double>(std::min(first, kMaxInflated)), "reading it", path);
  data.resize(std::min(first, kMaxInflated));
  std::size_t have = 0, checked = 0;
  int gzip = -1;  // unknown until two bytes are in
  for (;;) {
    if (have == data.size()) {
      if (data.size() >= kMaxInflated) throw InputError(path, 0, "file is too large");
      const std::size_t grown = std::min(data.size() * 2, kMaxInflated);
      check_memory(static_cast<double>(data.size() + grown), "reading more than " + size_text(static_cast<double>(have)),
                   path);
      data.resize(grown);
    }
    ssize_t n = ::read(fd, data.data() + have, data.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, 0, "cannot read: " + errno_text(errno));
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
    if (gzip < 0 && have >= 2) gzip = gz::is_gzip(std::string_view(data.data(), have));
    if (text && gzip == 0) {
      if (scan::has_binary(std::string_view(data.data() + checked, have - checked))) {
        data.resize(have);
        std::string lf;
        scan::check_text(scan::cr_only_to_lf(data, lf), path);  // throws, naming the byte's line
      }
      checked = have;
    }
  }
  data.resize(have);
  if (gz::is_gzip(data)) return gz::inflate(data, path, kMaxInflated, text);
  return data;
}

}  // namespace

std::string read_file(const std::string& path) { return read_whole(path, false); }

std::string read_text_file(const std::string& path) { return read_whole(path, true); }

void write_file_atomic(const std::string& path, const std::string& contents) {
  OutputFiles out;  // (not through write_files_atomic: its list would copy the contents)
  out.write(out.open(path), contents);
  out.publish();
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  OutputFiles out;
  for (const auto& [path, contents] : files) out.write(out.open(path), contents);
  out.publish();
}

}  // namespace posegeo
