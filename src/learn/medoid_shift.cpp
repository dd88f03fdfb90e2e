#include "posegeo/learn/medoid_shift.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace posegeo {
namespace {

void check_input(const Eigen::MatrixXd& D) {
  if (D.rows() != D.cols())
    throw std::invalid_argument("medoid_shift: distance matrix is " + std::to_string(D.rows()) +
                                "x" + std::to_string(D.cols()) + ", not square");
  if (!D.allFinite()) throw std::invalid_argument("medoid_shift: non-finite distance");
}

void check_bandwidth(double h) {
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument("medoid_shift: bandwidth must be finite and > 0");
}

// The product goes through this distinct operand type so that its GEMM instantiation is not
// shared (ODR) with an OpenMP-compiled translation unit elsewhere in the program, whose
// parallel GEMM would block the sum differently per thread count; here it is always serial.
using MatrixView = Eigen::Map<const Eigen::MatrixXd, Eigen::Unaligned, Eigen::OuterStride<>>;

struct Workspace {
  Eigen::MatrixXd W;  // W(k, i) = w_ik
  Eigen::MatrixXd S;  // S(j, i) = Σ_k D_jk² w_ik
};

// The inputs of one medoid-shift run that do not depend on h.
struct Prepared {
  Eigen::MatrixXd D2;  // D∘D
  Eigen::MatrixXd Dt;  // Dᵀ, only when D is not exactly symmetric (W(k, i) needs D(i, k))
  const Eigen::MatrixXd* kernel_distances;
};

void prepare(const Eigen::MatrixXd& D, Prepared& p) {
  p.D2 = D.cwiseAbs2();
  p.kernel_distances = &D;
  if (D != D.transpose()) {
    p.Dt = D.transpose();
    p.kernel_distances = &p.Dt;
  }
}

// m(i) = argmin_j S(j, i), smallest j on ties.
std::vector<int> shift_map(const Prepared& p, double h, Workspace& ws) {
  const Eigen::MatrixXd& D2 = p.D2;
  const Eigen::Index n = D2.rows();
  // −½(D/h)² rather than −D²/(2h²): no 0·inf when h² underflows.
  ws.W = (-0.5 * (p.kernel_distances->array() / h).square()).exp().matrix();
  ws.S.resize(n, n);
  const MatrixView a(D2.data(), n, n, Eigen::OuterStride<>(n));
  const MatrixView b(ws.W.data(), n, n, Eigen::OuterStride<>(n));
  ws.S.noalias() = a * b;
  std::vector<int> m(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* col = ws.S.col(i).data();
    Eigen::Index best = 0;
    for (Eigen::Index j = 1; j < n; ++j)
      if (col[j] < col[best]) best = j;
    m[static_cast<std::size_t>(i)] = static_cast<int>(best);
  }
  return m;
}

// Follows m from every point to its fixed point; numbers clusters by first appearance.
MedoidShiftResult clusters_of(const std::vector<int>& m) {
  const auto n = static_cast<int>(m.size());
  std::vector<int> mode(m.size(), -1), on_path(m.size(), 0), path;
  for (int i = 0; i < n; ++i) {
    if (mode[i] >= 0) continue;
    path.clear();
    int j = i;
    while (mode[j] < 0 && !on_path[j]) {
      on_path[j] = 1;
      path.push_back(j);
      j = m[j];
    }
    int root = mode[j];
    if (root < 0) {  // j closes a cycle on this path (length 1 for a fixed point)
      const auto start = std::find(path.begin(), path.end(), j);
      root = *std::min_element(start, path.end());
    }
    for (int p : path) mode[p] = root;
  }
  MedoidShiftResult r;
  r.labels.resize(m.size());
  std::vector<int> label_of(m.size(), -1);
  for (int i = 0; i < n; ++i) {
    int& l = label_of[mode[i]];
    if (l < 0) {
      l = r.clusters++;
      r.modes.push_back(mode[i]);
    }
    r.labels[i] = l;
  }
  return r;
}

}  // namespace

std::vector<int> medoid_shift_map(const Eigen::MatrixXd& D, double bandwidth) {
  check_input(D);
  check_bandwidth(bandwidth);
  Prepared p;
  prepare(D, p);
  Workspace ws;
  return shift_map(p, bandwidth, ws);
}

MedoidShiftResult medoid_shift(const Eigen::MatrixXd& D, double bandwidth) {
  return clusters_of(medoid_shift_map(D, bandwidth));
}

std::optional<BandwidthSearch> bandwidth_for_clusters(const Eigen::MatrixXd& D, int k,
                                                      int max_steps) {
  check_input(D);
  const auto n = static_cast<int>(D.rows());
  if (k < 1 || k > n) return std::nullopt;

  double d_min = std::numeric_limits<double>::infinity(), d_max = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      const double d = std::abs(D(i, j));
      if (d > 0) d_min = std::min(d_min, d);
      d_max = std::max(d_max, d);
    }

  Prepared p;
  prepare(D, p);
  Workspace ws;
  auto run = [&](double h) { return clusters_of(shift_map(p, h, ws)); };

  if (d_max == 0) {  // all points coincide: one cluster at any bandwidth
    if (k != 1) return std::nullopt;
    return BandwidthSearch{1.0, run(1.0), 0};
  }

  // Every off-diagonal weight < e^-10/n: each distinct point is its own medoid.
  double lo = d_min / std::sqrt(2.0 * std::log(static_cast<double>(n)) + 20.0);
  MedoidShiftResult at_lo = run(lo);
  if (at_lo.clusters == k) return BandwidthSearch{lo, std::move(at_lo), 0};
  if (at_lo.clusters < k) return std::nullopt;

  double hi = 4.0 * d_max;
  MedoidShiftResult at_hi = run(hi);
  // Weights -> 1 as h grows (exactly 1 past ~1e8·d_max): one cluster, the global medoid.
  for (int i = 0; i < 64 && at_hi.clusters > k; ++i) {
    hi *= 2.0;
    at_hi = run(hi);
  }
  if (at_hi.clusters == k) return BandwidthSearch{hi, std::move(at_hi), 0};
  if (at_hi.clusters > k) return std::nullopt;

  for (int step = 1; step <= max_steps; ++step) {
    const double mid = std::exp(0.5 * (std::log(lo) + std::log(hi)));
    if (!(mid > lo && mid < hi)) break;  // bracket exhausted in double precision
    MedoidShiftResult r = run(mid);
    if (r.clusters == k) return BandwidthSearch{mid, std::move(r), step};
    (r.clusters > k ? lo : hi) = mid;
  }
  return std::nullopt;
}

}  // namespace posegeo
