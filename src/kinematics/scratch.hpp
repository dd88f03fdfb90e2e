#pragma once
// Per-thread scratch memory of the kinematics functions (private).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace posegeo::detail {

// Per-thread scratch memory, grown on demand and then reused (no allocation per
// call). Arrays are handed out 64-byte aligned (a cache line, one AVX-512
// register), so vector loads never straddle two lines.
class Scratch {
 public:
  // Room for arrays of the given sizes (in doubles); writes their starts to out.
  template <std::size_t N>
  void get(const std::size_t (&sizes)[N], double* (&out)[N]) {
    std::size_t total = 0;
    for (std::size_t n : sizes) total += round_up(n);
    if (buf_.size() < total + kAlign) buf_.resize(total + kAlign);
    double* p = buf_.data();
    p += (kAlign - reinterpret_cast<std::uintptr_t>(p) / sizeof(double) % kAlign) % kAlign;
    for (std::size_t i = 0; i < N; ++i) {
      out[i] = p;
      p += round_up(sizes[i]);
    }
  }

 private:
  static constexpr std::size_t kAlign = 8;  // doubles
  static std::size_t round_up(std::size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }
  std::vector<double> buf_;
};

}  // namespace posegeo::detail
