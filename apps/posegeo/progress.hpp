#pragma once
// Progress of long work on stderr: a redrawn bar when stderr is a terminal,
// otherwise a plain line every few seconds (for logs).
#include <chrono>
#include <cstddef>
#include <string>

namespace posegeo::cli {

class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  void update(std::size_t done);  // from one thread only
  void finish();

 private:
  std::string label_;
  std::size_t total_;
  bool tty_;
  bool done_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace posegeo::cli
