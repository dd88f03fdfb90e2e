#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace posegeo::cli {

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() { finish(); }

void Progress::update(std::size_t done) {
  if (done_) return;
  auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.1 : 5.0)) return;
  last_ = now;
  const double frac = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
  if (tty_) {
    constexpr int width = 30;
    const int fill = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r%s [%.*s%*s] %5.1f%% eta %.0fs ", label_.c_str(), fill,
                 "##############################", width - fill, "", 100 * frac, eta);
  } else {
    std::fprintf(stderr, "%s: %.1f%% (%zu/%zu), eta %.0fs\n", label_.c_str(), 100 * frac, done, total_, eta);
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (done_) return;
  done_ = true;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // Short jobs stay silent; long ones end with one summary line.
  if (elapsed < 1.0 && !tty_) return;
  if (tty_) std::fprintf(stderr, "\r\033[K");
  if (elapsed >= 1.0) std::fprintf(stderr, "%s: done in %.1fs\n", label_.c_str(), elapsed);
  std::fflush(stderr);
}

}  // namespace posegeo::cli
