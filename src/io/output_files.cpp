#include "posegeo/io/output_files.hpp"
#include "io/temporaries.hpp"

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>

#include "posegeo/core/error.hpp"

namespace posegeo {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

// ---- temporaries a signal handler may have to delete --------------------------
// A fixed table (no allocation in the handler): state 0 free, 1 being changed, 2 live.
struct TempSlot {
  std::atomic<int> state{0};
  char path[PATH_MAX];
};
TempSlot g_temps[64];

int register_temp(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;  // still removed by ~OutputFiles, not by a signal
  for (int i = 0; i < 64; ++i) {
    int expected = 0;
    if (g_temps[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_temps[i].path, path.c_str(), path.size() + 1);
      g_temps[i].state.store(2);
      return i;
    }
  }
  return -1;
}

void unregister_temp(const std::string& path) noexcept {
  for (auto& slot : g_temps) {
    int expected = 2;
    if (slot.state.load() == 2 && std::strcmp(slot.path, path.c_str()) == 0 &&
        slot.state.compare_exchange_strong(expected, 1)) {
      slot.state.store(0);
      return;
    }
  }
}

std::string folder_of(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

// The canonical spelling of a path that may not exist yet (its folder does).
std::string canonical_spelling(const std::string& path) {
  std::error_code ec;
  // Absolute first: weakly_canonical leaves a relative path with no existing prefix
  // ("D.npy") relative, while "./D.npy" comes back absolute.
  const auto abs = std::filesystem::absolute(path, ec);
  if (ec) return path;
  const auto p = std::filesystem::weakly_canonical(abs, ec);
  return ec ? path : p.string();
}

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

// Where `path` lands, or in `problem` why posegeo will not write there.
OutputTarget target_of(const std::string& path, std::string& problem) {
  OutputTarget t{path, path, false};
  auto refuse = [&](std::string why) {
    problem = std::move(why);
    return t;
  };
  if (path.empty()) return refuse("empty output path");
  if (std::filesystem::path(path).filename().empty()) return refuse("is a folder, not a file");
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) return refuse("cannot write: " + errno_text(errno));
  } else {
    if (S_ISLNK(st.st_mode) && ::stat(path.c_str(), &st) != 0)
      return refuse("is a symlink to a missing file (posegeo follows output symlinks; remove the link or "
                    "create its target)");
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      // Opened by the name given: /dev/stdout is a link to a pipe that has no path.
      if (::access(path.c_str(), W_OK) != 0) return refuse("cannot write: " + errno_text(errno));
      t.write_through = true;
      return t;
    }
    if (!S_ISREG(st.st_mode))
      return refuse(std::string("is ") + kind_of(st.st_mode) +
                    " (posegeo writes regular files, and writes through character devices and FIFOs)");
    // A symlink to a regular file is followed deliberately: the target is replaced, the link stays.
    char buf[PATH_MAX];
    if (::realpath(path.c_str(), buf) == nullptr) return refuse("cannot write: " + errno_text(errno));
    t.final_path = buf;
  }
  const std::string dir = folder_of(t.final_path);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return refuse("folder " + dir + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0) return refuse("folder " + dir + " is not writable");
  return t;
}

}  // namespace

OutputTarget resolve_output(const std::string& path) {
  std::string problem;
  OutputTarget t = target_of(path, problem);
  if (!problem.empty()) throw UsageError(path.empty() ? problem : path + ": " + problem);
  return t;
}

void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
  struct Id {
    dev_t dev;
    ino_t ino;
    std::string name;
  };
  std::vector<Id> ins;
  for (const std::string& in : inputs) {
    struct stat st {};
    if (!in.empty() && ::stat(in.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ins.push_back({st.st_dev, st.st_ino, in});
  }
  std::vector<std::pair<OutputTarget, std::string>> seen;  // target, canonical final path
  std::vector<Id> out_ids;
  for (const std::string& out : outputs) {
    const OutputTarget t = resolve_output(out);
    if (t.write_through) continue;  // nothing is replaced there: any number may share it
    const std::string canon = canonical_spelling(t.final_path);
    for (const auto& [other, other_canon] : seen)
      if (other_canon == canon)
        throw UsageError(out + ": is the same file as the output " + other.path + " (give each output its own path)");
    struct stat st {};
    if (::stat(t.final_path.c_str(), &st) == 0) {
      for (const Id& in : ins)
        if (in.dev == st.st_dev && in.ino == st.st_ino)
          throw UsageError(out + ": is the input " + in.name + " (an output never replaces an input)");
      for (const Id& o : out_ids)
        if (o.dev == st.st_dev && o.ino == st.st_ino)
          throw UsageError(out + ": is the same file as the output " + o.name + " (give each output its own path)");
      out_ids.push_back({st.st_dev, st.st_ino, out});
    }
    seen.emplace_back(t, canon);
  }
}

OutputFiles::~OutputFiles() { discard(); }

void OutputFiles::discard() noexcept {
  for (File& f : files_) {
    if (f.fd >= 0) ::close(f.fd);
    f.fd = -1;
    if (!f.tmp.empty()) {
      ::unlink(f.tmp.c_str());
      unregister_temp(f.tmp);
      f.tmp.clear();
    }
  }
  files_.clear();
}

void OutputFiles::fail(std::size_t i, int err, const char* what) {
  const std::string path = files_[i].target.path;
  discard();
  throw InputError(path, 0, std::string(what) + ": " + errno_text(err));
}

std::size_t OutputFiles::open(const std::string& path) {
  File f;
  std::string problem;
  f.target = target_of(path, problem);
  if (!problem.empty()) throw InputError(path, 0, problem);
  if (f.target.write_through) {
    f.fd = ::open(f.target.final_path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (f.fd < 0) throw InputError(path, 0, "cannot write: " + errno_text(errno));
    files_.push_back(std::move(f));
    return files_.size() - 1;
  }
  struct stat st {};
  if (::stat(f.target.final_path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) f.mode = st.st_mode & 07777;
  f.tmp = temporary_beside(f.target.final_path);
  f.fd = ::open(f.tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (f.fd < 0) {
    const int e = errno;
    unregister_temp(f.tmp);
    throw InputError(path, 0, "cannot write: " + errno_text(e));
  }
  if (f.mode >= 0) (void)::fchmod(f.fd, static_cast<mode_t>(f.mode));
  files_.push_back(std::move(f));
  return files_.size() - 1;
}

void OutputFiles::write(std::size_t i, std::string_view bytes) { write(i, bytes.data(), bytes.size()); }

void OutputFiles::write(std::size_t i, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    // At most 1 GiB per call (Linux writes at most 2 GiB - 4 KiB anyway).
    const ssize_t n = ::write(files_[i].fd, p, std::min<std::size_t>(size, std::size_t{1} << 30));
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(i, errno, "cannot write");
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

void OutputFiles::publish() {
  for (std::size_t i = 0; i < files_.size(); ++i) {
    if (::close(files_[i].fd) != 0) {
      files_[i].fd = -1;
      fail(i, errno, "cannot write");
    }
    files_[i].fd = -1;
  }
  // What was checked before the work must still hold: never rename over a
  // non-regular file that appeared meanwhile.
  for (std::size_t i = 0; i < files_.size(); ++i) {
    if (files_[i].tmp.empty()) continue;
    struct stat st {};
    if (::lstat(files_[i].target.final_path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
      const std::string path = files_[i].target.path;
      discard();
      throw InputError(path, 0, std::string("became ") + kind_of(st.st_mode) + " while posegeo ran: not replaced");
    }
  }
  for (std::size_t i = 0; i < files_.size(); ++i) {
    File& f = files_[i];
    if (f.tmp.empty()) continue;
    if (::rename(f.tmp.c_str(), f.target.final_path.c_str()) != 0) fail(i, errno, "cannot write");
    unregister_temp(f.tmp);
    f.tmp.clear();
  }
  files_.clear();
}

std::string temporary_beside(const std::string& final_path) {
  static std::atomic<unsigned long> counter{0};
  const auto stamp = static_cast<unsigned long>(std::chrono::steady_clock::now().time_since_epoch().count());
  // Unique among processes (pid), threads (counter) and reruns (time stamp).
  const std::string suffix = ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1)) +
                             "." + std::to_string(stamp % 1000000007ul);
  // The name must fit in a folder entry (NAME_MAX, 255 bytes) whatever the final
  // name's length: a long one is cut, at a UTF-8 character's start, to make room.
  const std::size_t slash = final_path.rfind('/'), start = slash == std::string::npos ? 0 : slash + 1;
  std::size_t keep = final_path.size() - start;
  if (keep + suffix.size() > NAME_MAX) {
    keep = NAME_MAX - suffix.size();
    while (keep > 0 && (static_cast<unsigned char>(final_path[start + keep]) & 0xC0) == 0x80) --keep;
  }
  std::string tmp = final_path.substr(0, start + keep) + suffix;
  // Registered before it exists, so a signal between open and registration leaves nothing.
  register_temp(tmp);
  return tmp;
}

void release_temporary(const std::string& tmp) noexcept { unregister_temp(tmp); }

void remove_temporary_files() noexcept {
  for (auto& slot : g_temps)
    if (slot.state.load() == 2) ::unlink(slot.path);
}

}  // namespace posegeo
