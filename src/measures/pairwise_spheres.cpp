// The spheres measure as a matrix: sqrt(Σ_b (l_b·∠(u_b, v_b))²).
//
// Bone directions are computed once per pose (bone_directions). Per pair and
// bone the angle is 2·atan2(‖u − v‖, ‖u + v‖): for vectors of equal length (u
// and v are rotations of the same d_b) it equals atan2(‖u×v‖, u·v), it is as
// accurate at 0 and π, and it needs no cross product. The atan2 is vectorised
// over the lanes, one pair each (pairwise_simd.hpp). Bones of zero length, and bones whose
// direction is the same in every pose (angle exactly 0), are left out.
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "pairwise_kernels.hpp"
#include "pairwise_scratch.hpp"
#include "pairwise_simd.hpp"
#include "pairwise_tiles.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo::detail {
namespace {

using namespace simd;

constexpr int kV = 2;  // vectors of lanes per block (16 output rows)
constexpr int kTile = 96;
static_assert(kTile % (kV * W) == 0);

// u of every pose: poses × (3·bones), row-major, into `u`.
void directions(const Skeleton& s, const Rows& thetas, int threads, double* u) {
  const Eigen::Index n = thetas.rows();
  const int nb = s.num_bones();
#pragma omp parallel num_threads(threads)
  {
    Eigen::Matrix3Xd ui(3, nb);
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      bone_directions(s, thetas.row(i).transpose(), ui);
      std::copy(ui.data(), ui.data() + 3 * nb, u + i * 3 * nb);
    }
  }
}

struct Tables {
  std::vector<int> bones;       // the bones that count
  std::vector<double> weight;   // 2·l_b for those
  std::ptrdiff_t lanes_ld = 0;
  const double* lanes = nullptr;  // [3·k + xyz][output row], padded
  const double* bcast = nullptr;  // output-column poses: [col][3·bone + xyz]
  int bcast_stride = 0;
};

// out = sqrt(Σ_k (w_k·atan2(‖u − v‖, ‖u + v‖))²) for kV·W rows at L against one column.
[[gnu::noinline]] void block(const Tables& t, const double* __restrict L, const double* __restrict B,
                             vd (&out)[kV]) {
  vd acc[kV];
  for (int v = 0; v < kV; ++v) acc[v] = splat(0.0);
  const int nb = static_cast<int>(t.bones.size());
  for (int k = 0; k < nb; ++k) {
    const double* u = B + 3 * t.bones[k];
    const double bx = u[0], by = u[1], bz = u[2];
    const double w = t.weight[k];
    for (int v = 0; v < kV; ++v) {
      const vd x = load(L + (3 * k) * t.lanes_ld + v * W);
      const vd y = load(L + (3 * k + 1) * t.lanes_ld + v * W);
      const vd z = load(L + (3 * k + 2) * t.lanes_ld + v * W);
      const vd mx = x - bx, my = y - by, mz = z - bz;
      const vd px = x + bx, py = y + by, pz = z + bz;
      const vd m2 = mz * mz + (my * my + mx * mx);
      const vd p2 = pz * pz + (py * py + px * px);
      const vd a = w * vatan2_sq(m2, p2);  // l·∠ = 2l·atan2(‖u − v‖, ‖u + v‖)
      acc[v] = a * a + acc[v];
    }
  }
  for (int v = 0; v < kV; ++v) out[v] = vsqrt(acc[v]);
}

}  // namespace

void spheres_distances(const Skeleton& s, const Rows& a, const Rows* b, const KernelRun& run) {
  const Shape sh{a.rows(), b ? b->rows() : a.rows(), b == nullptr, run.out};
  if (sh.rows == 0 || sh.cols == 0) return;
  const int stride = 3 * s.num_bones();
  ScratchBuffer ua(a.rows() * stride);
  ScratchBuffer ub(b ? b->rows() * stride : 0);
  directions(s, a, run.threads, ua.data());
  if (b) directions(s, *b, run.threads, ub.data());

  Tables t;
  for (int bone = 0; bone < s.num_bones(); ++bone) {
    if (!(s.sphere_lengths[bone] > 0)) continue;
    // A bone pointing the same way in every pose adds exact zeros.
    bool varies = false;
    const double* first = ua.data() + 3 * bone;
    for (const ScratchBuffer* u : {&ua, &ub})
      for (std::size_t i = 0; i * stride < u->size() && !varies; ++i)
        for (int e = 0; e < 3; ++e) varies |= (*u)[i * stride + 3 * bone + e] != first[e];
    if (!varies) continue;
    t.bones.push_back(bone);
    t.weight.push_back(2 * s.sphere_lengths[bone]);
  }
  const int nb = static_cast<int>(t.bones.size());
  t.lanes_ld = round_up(sh.rows, kTile);
  ScratchBuffer lanes(std::max<std::size_t>(1, 3 * static_cast<std::size_t>(nb) * t.lanes_ld));
  for (int k = 0; k < nb; ++k)
    for (int e = 0; e < 3; ++e) {
      double* row = lanes.data() + (3 * k + e) * t.lanes_ld;
      for (std::ptrdiff_t r = 0; r < sh.rows; ++r) row[r] = ua[r * stride + 3 * t.bones[k] + e];
      std::fill(row + sh.rows, row + t.lanes_ld, 0.0);
    }
  t.lanes = lanes.data();
  t.bcast = b ? ub.data() : ua.data();
  t.bcast_stride = stride;

  const auto tiles = tile_list(sh, kTile);
  zero_diagonal(sh);
  run_tasks(
      tiles.size(), total_pairs(sh), run.threads, run.progress, [] { return 0; },
      [&](std::size_t task, int) {
        const auto [i, j] = tiles[task];
        std::size_t pairs = 0;
        vd val[kV];
        const std::ptrdiff_t c1 = std::min<std::ptrdiff_t>((j + 1) * kTile, sh.cols);
        for (std::ptrdiff_t c = j * kTile; c < c1; ++c)
          for (std::ptrdiff_t rb = i * kTile; rb < (i + 1) * kTile; rb += kV * W) {
            if (rb >= sh.rows || (sh.symmetric && rb >= c)) break;
            block(t, t.lanes + rb, t.bcast + c * t.bcast_stride, val);
            pairs += store_lanes<kV>(sh, rb, c, val);
          }
        return pairs;
      });
}

}  // namespace posegeo::detail
