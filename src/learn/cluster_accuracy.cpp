#include "posegeo/learn/cluster_accuracy.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace posegeo {
namespace {

std::vector<int> encode(const std::vector<int>& labels, int& count) {
  std::vector<int> values(labels);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  count = static_cast<int>(values.size());
  std::vector<int> code(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    code[i] = static_cast<int>(std::lower_bound(values.begin(), values.end(), labels[i]) -
                               values.begin());
  return code;
}

// Minimum-cost perfect assignment on a square cost matrix (Hungarian algorithm with
// potentials, O(N³)). Returns row_of[col]. Integer costs: exact and deterministic.
std::vector<int> hungarian(const std::vector<std::vector<long long>>& cost) {
  const int N = static_cast<int>(cost.size());
  const long long inf = std::numeric_limits<long long>::max() / 4;
  std::vector<long long> u(N + 1, 0), v(N + 1, 0), minv(N + 1);
  std::vector<int> p(N + 1, 0), way(N + 1, 0);  // p[col] = row (1-based), 0 = free
  std::vector<char> used(N + 1);
  for (int row = 1; row <= N; ++row) {
    p[0] = row;
    int col0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[col0] = 1;
      const int r0 = p[col0];
      long long delta = inf;
      int col1 = 0;
      for (int col = 1; col <= N; ++col) {
        if (used[col]) continue;
        const long long cur = cost[r0 - 1][col - 1] - u[r0] - v[col];
        if (cur < minv[col]) {
          minv[col] = cur;
          way[col] = col0;
        }
        if (minv[col] < delta) {
          delta = minv[col];
          col1 = col;
        }
      }
      for (int col = 0; col <= N; ++col) {
        if (used[col]) {
          u[p[col]] += delta;
          v[col] -= delta;
        } else {
          minv[col] -= delta;
        }
      }
      col0 = col1;
    } while (p[col0] != 0);
    do {
      const int col1 = way[col0];
      p[col0] = p[col1];
      col0 = col1;
    } while (col0 != 0);
  }
  std::vector<int> row_of(N);
  for (int col = 1; col <= N; ++col) row_of[col - 1] = p[col] - 1;
  return row_of;
}

}  // namespace

double cluster_accuracy(const std::vector<int>& clusters, const std::vector<int>& classes) {
  if (clusters.size() != classes.size())
    throw std::invalid_argument("cluster_accuracy: clusters and classes differ in size");
  if (clusters.empty()) throw std::invalid_argument("cluster_accuracy: no points");
  int nc = 0, nk = 0;
  const std::vector<int> cl = encode(clusters, nc), cs = encode(classes, nk);
  const int N = std::max(nc, nk);
  // Square contingency table (padded with empty rows/columns); maximise matches.
  std::vector<std::vector<long long>> count(N, std::vector<long long>(N, 0));
  for (std::size_t i = 0; i < cl.size(); ++i) ++count[cl[i]][cs[i]];
  long long most = 0;
  for (const auto& row : count)
    for (long long x : row) most = std::max(most, x);
  std::vector<std::vector<long long>> cost(N, std::vector<long long>(N));
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) cost[r][c] = most - count[r][c];
  const std::vector<int> row_of = hungarian(cost);
  long long matched = 0;
  for (int c = 0; c < N; ++c) matched += count[row_of[c]][c];
  return static_cast<double>(matched) / static_cast<double>(clusters.size());
}

}  // namespace posegeo
