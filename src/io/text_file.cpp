#include "posegeo/io/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "gzip.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/output_files.hpp"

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

void write_file_atomic(const std::string& path, const std::string& contents) {
  write_files_atomic({{path, contents}});
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  OutputFiles out;
  for (const auto& [path, contents] : files) out.write(out.open(path), contents);
  out.publish();
}

}  // namespace posegeo
