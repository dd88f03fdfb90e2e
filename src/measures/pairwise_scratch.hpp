#pragma once
// Reusable per-thread buffers for the pairwise tables (private to src/measures).
//
// Fresh memory costs one page fault per 4 KiB on first touch: about 10 µs each
// on the development VM (0.4 GB/s), which for the O(n·dims) tables is as much
// time as the kernels themselves. A ScratchBuffer takes its memory from a small
// pool owned by the calling thread and gives it back on destruction, so
// repeated calls work in pages that are already mapped. Each thread keeps at
// most kKeep buffers of at most kKeepBytes each.
#include <cstddef>
#include <utility>
#include <vector>

namespace posegeo::detail {

class ScratchBuffer {
 public:
  explicit ScratchBuffer(std::size_t n) {
    auto& p = pool();
    if (!p.empty()) {
      // The largest free buffer: the one most likely to need no growth.
      std::size_t best = 0;
      for (std::size_t i = 1; i < p.size(); ++i)
        if (p[i].capacity() > p[best].capacity()) best = i;
      v_ = std::move(p[best]);
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(best));
    }
    v_.resize(n);
  }
  ~ScratchBuffer() {
    auto& p = pool();
    if (p.size() < kKeep && v_.capacity() * sizeof(double) <= kKeepBytes) p.push_back(std::move(v_));
  }
  ScratchBuffer(const ScratchBuffer&) = delete;
  ScratchBuffer& operator=(const ScratchBuffer&) = delete;

  double* data() { return v_.data(); }
  const double* data() const { return v_.data(); }
  std::size_t size() const { return v_.size(); }
  double& operator[](std::size_t i) { return v_[i]; }
  const double& operator[](std::size_t i) const { return v_[i]; }

 private:
  static constexpr std::size_t kKeep = 6;
  static constexpr std::size_t kKeepBytes = std::size_t{64} << 20;
  static std::vector<std::vector<double>>& pool() {
    thread_local std::vector<std::vector<double>> p;
    return p;
  }
  std::vector<double> v_;
};

}  // namespace posegeo::detail
