#pragma once
// The one way posegeo writes files (docs/limits.md, "Outputs"): every output of a
// command is checked before any work, written to a temporary beside its final
// path, and all of them are renamed into place together once all are complete.
//
// - An existing regular file is replaced (its permission bits kept); a symlink is
//   followed (its target is replaced, the link stays); a character device or a
//   FIFO (/dev/null, /dev/stdout, a named pipe) is written through, with no
//   temporary; a folder, block device or socket is refused. A non-regular file is
//   never replaced.
// - No output may be the same file as an input or as another output: compared by
//   file identity (st_dev, st_ino) for existing files and by the canonical path
//   for new ones, never by spelling.
// - Temporaries are registered so that remove_temporary_files() (async-signal-
//   safe: the CLI calls it from its SIGINT/SIGTERM/SIGHUP handler) deletes them.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace posegeo {

// Where an output lands.
struct OutputTarget {
  std::string path;        // as given (for messages)
  std::string final_path;  // symlinks followed: the file that is replaced or created
  bool write_through = false;  // character device or FIFO: written in place
};

// The checks above for one path; throws UsageError (exit 2) naming it.
OutputTarget resolve_output(const std::string& path);

// Checks every output of a command before any work: each resolves, and none is
// the same file as an input (inputs that do not exist are skipped; "FILE@INDEX"
// pose references must be given as FILE) or as another output. Throws UsageError.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs = {});

// The outputs of one command, published together.
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();  // removes every temporary that was not published

  // Opens output `path` (the rules of resolve_output, then a fresh temporary);
  // returns its index. Throws InputError naming the path when it is refused or
  // cannot be created (the CLI has refused bad paths earlier, with check_outputs).
  std::size_t open(const std::string& path);
  // Appends bytes to output i (streamed: nothing is held in memory). InputError on failure.
  void write(std::size_t i, std::string_view bytes);
  void write(std::size_t i, const void* data, std::size_t size);
  // Closes every output and renames each temporary over its final path. A failure
  // before the first rename leaves every existing file untouched.
  void publish();

 private:
  struct File {
    OutputTarget target;
    std::string tmp;  // empty for write-through
    int fd = -1;
    int mode = -1;    // permission bits of the file replaced, -1 for a new one
  };
  [[noreturn]] void fail(std::size_t i, int err, const char* what);
  void discard() noexcept;
  std::vector<File> files_;
};

// Deletes every registered temporary now. Async-signal-safe (unlink only).
void remove_temporary_files() noexcept;


}  // namespace posegeo
