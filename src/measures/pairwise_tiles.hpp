#pragma once
// Tiling and result stores shared by the pairwise kernels (private to src/measures).
//
// Lanes run over output rows r (consecutive rows of one output column c), so a
// vector of results is one contiguous store into the column-major matrix; the
// symmetric case mirrors each value to (c, r). In the symmetric case only
// r < c is stored.
#include <cstddef>
#include <utility>
#include <vector>

#include "pairwise_parallel.hpp"
#include "pairwise_simd.hpp"

namespace posegeo::detail {

struct Shape {
  std::ptrdiff_t rows = 0, cols = 0;  // output size
  bool symmetric = false;
  OutView out;
};

inline std::ptrdiff_t round_up(std::ptrdiff_t n, std::ptrdiff_t m) { return (n + m - 1) / m * m; }

// Stores V vectors of lanes for rows rb… of column c; returns the pairs stored.
template <int V>
inline std::size_t store_lanes(const Shape& sh, std::ptrdiff_t rb, std::ptrdiff_t c, const simd::vd (&val)[V]) {
  constexpr int n = V * simd::W;
  if (c >= sh.cols) return 0;
  double* col = &sh.out(0, c);
  if (rb + n <= sh.rows && (!sh.symmetric || rb + n <= c)) {
    for (int v = 0; v < V; ++v) simd::store(col + rb + v * simd::W, val[v]);
    if (sh.symmetric)
      for (int v = 0; v < V; ++v)
        for (int l = 0; l < simd::W; ++l) sh.out(c, rb + v * simd::W + l) = val[v][l];
    return n;
  }
  std::size_t pairs = 0;
  for (int v = 0; v < V; ++v)
    for (int l = 0; l < simd::W; ++l) {
      const std::ptrdiff_t r = rb + v * simd::W + l;
      if (r >= sh.rows || (sh.symmetric && r >= c)) continue;
      col[r] = val[v][l];
      if (sh.symmetric) sh.out(c, r) = val[v][l];
      ++pairs;
    }
  return pairs;
}

// Square tiles of `edge` covering the output: the upper triangle of tiles when
// symmetric (tile (i, j): rows i·edge…, columns j·edge…), all tiles otherwise.
inline std::vector<std::pair<int, int>> tile_list(const Shape& sh, std::ptrdiff_t edge) {
  std::vector<std::pair<int, int>> tiles;
  const std::ptrdiff_t tr = (sh.rows + edge - 1) / edge, tc = (sh.cols + edge - 1) / edge;
  for (std::ptrdiff_t j = 0; j < tc; ++j)
    for (std::ptrdiff_t i = 0; i < (sh.symmetric ? j + 1 : tr); ++i)
      tiles.emplace_back(static_cast<int>(i), static_cast<int>(j));
  return tiles;
}

inline std::size_t total_pairs(const Shape& sh) {
  return sh.symmetric ? static_cast<std::size_t>(sh.rows) * static_cast<std::size_t>(sh.rows - 1) / 2
                      : static_cast<std::size_t>(sh.rows) * static_cast<std::size_t>(sh.cols);
}

inline void zero_diagonal(const Shape& sh) {
  if (sh.symmetric)
    for (std::ptrdiff_t i = 0; i < sh.rows; ++i) sh.out(i, i) = 0.0;
}

}  // namespace posegeo::detail
