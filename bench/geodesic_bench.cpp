// The geodesic on real walking frames (subject 16, trial 16_15), N = 10, one
// thread: time per geodesic over random pairs (median, mean, 90th percentile,
// thread CPU time) for each solver, the solver iterations and the cost of one,
// and geodesic-approx on one pair. Run from the repository root (or set POSEGEO_DATA).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "bench_data.hpp"
#include "posegeo/geodesic.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/kinematics.hpp"
#include "posegeo/measures.hpp"

namespace {

using namespace posegeo;

struct Walk {
  Skeleton skeleton;
  Motion motion;
  std::vector<std::pair<int, int>> pairs;  // random frame pairs, fixed seed
};

const Walk* walk() {
  static const Walk* w = [] () -> const Walk* {
    try {
      const std::string dir = bench::data_dir();
      auto* x = new Walk;
      x->skeleton = read_asf(dir + "/subjects/16/16.asf");
      x->motion = read_amc(dir + "/subjects/16/16_15.amc.gz", x->skeleton);
      std::mt19937 rng(2012);
      std::uniform_int_distribution<int> pick(0, x->motion.frames() - 1);
      while (x->pairs.size() < 64) {
        const int i = pick(rng), j = pick(rng);
        if (i != j) x->pairs.emplace_back(i, j);
      }
      return x;
    } catch (const std::exception&) {
      return nullptr;
    }
  }();
  return w;
}

double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// One benchmark iteration solves all 64 pairs; the counters describe one geodesic.
void geodesics(benchmark::State& state, GeodesicOptions options) {
  const Walk* w = walk();
  if (!w) return state.SkipWithError("CMU data not found (set POSEGEO_DATA)");
  std::vector<double> seconds;
  double solver_iterations = 0, solves = 0;
  for (auto _ : state) {
    for (const auto& [i, j] : w->pairs) {
      const double t0 = thread_seconds();
      const Geodesic g = geodesic(w->skeleton, w->motion.theta.row(i).transpose(), w->motion.theta.row(j).transpose(), options);
      seconds.push_back(thread_seconds() - t0);
      benchmark::DoNotOptimize(g.summary.length);
      solver_iterations += g.summary.iterations;
      solves += 1;
    }
  }
  std::sort(seconds.begin(), seconds.end());
  double total = 0;
  for (double s : seconds) total += s;
  state.counters["median_ms"] = 1e3 * seconds[seconds.size() / 2];
  state.counters["mean_ms"] = 1e3 * total / seconds.size();
  state.counters["p90_ms"] = 1e3 * seconds[seconds.size() * 9 / 10];
  state.counters["iterations"] = solver_iterations / solves;
  state.counters["us_per_iteration"] = 1e6 * total / std::max(solver_iterations, 1.0);
}

GeodesicOptions options(GeodesicSolver solver, bool exact_hessian = false,
                        CeresLinearSolver linear = CeresLinearSolver::Auto, bool limits = false) {
  GeodesicOptions o;
  o.solver = solver;
  o.exact_hessian = exact_hessian;
  o.ceres_linear_solver = linear;
  o.limits = limits;
  return o;
}

void BM_Geodesic_BlockTridiagonal(benchmark::State& s) { geodesics(s, options(GeodesicSolver::BlockTridiagonal)); }
void BM_Geodesic_BlockTridiagonal_EveryStep(benchmark::State& s) {  // Ceres' steps: no factor reuse
  GeodesicOptions o = options(GeodesicSolver::BlockTridiagonal);
  o.factor_reuse = 0;
  geodesics(s, o);
}
void BM_Geodesic_BlockTridiagonal_Newton(benchmark::State& s) {
  geodesics(s, options(GeodesicSolver::BlockTridiagonal, true));
}
void BM_Geodesic_BlockTridiagonal_Limits(benchmark::State& s) {
  geodesics(s, options(GeodesicSolver::BlockTridiagonal, false, CeresLinearSolver::Auto, true));
}
void BM_Geodesic_Ceres_SparseNormalCholesky(benchmark::State& s) {
  geodesics(s, options(GeodesicSolver::Ceres, false, CeresLinearSolver::SparseNormalCholesky));
}
void BM_Geodesic_Ceres_DenseNormalCholesky(benchmark::State& s) {
  geodesics(s, options(GeodesicSolver::Ceres, false, CeresLinearSolver::DenseNormalCholesky));
}
BENCHMARK(BM_Geodesic_BlockTridiagonal)->Unit(benchmark::kMillisecond)->Iterations(4);
BENCHMARK(BM_Geodesic_BlockTridiagonal_EveryStep)->Unit(benchmark::kMillisecond)->Iterations(4);
BENCHMARK(BM_Geodesic_BlockTridiagonal_Newton)->Unit(benchmark::kMillisecond)->Iterations(4);
BENCHMARK(BM_Geodesic_BlockTridiagonal_Limits)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Geodesic_Ceres_SparseNormalCholesky)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Geodesic_Ceres_DenseNormalCholesky)->Unit(benchmark::kMillisecond)->Iterations(1);

// geodesic-approx (N = 10) on one pair: N + 1 forward kinematics, or N − 1 with F(a), F(b) known.
void BM_GeodesicApprox(benchmark::State& state) {
  const Walk* w = walk();
  if (!w) return state.SkipWithError("CMU data not found (set POSEGEO_DATA)");
  const Eigen::VectorXd a = w->motion.theta.row(10).transpose(), b = w->motion.theta.row(300).transpose();
  for (auto _ : state) benchmark::DoNotOptimize(geodesic_approx_distance(w->skeleton, a, b, 10));
}
void BM_GeodesicApprox_EndsKnown(benchmark::State& state) {
  const Walk* w = walk();
  if (!w) return state.SkipWithError("CMU data not found (set POSEGEO_DATA)");
  const Eigen::VectorXd a = w->motion.theta.row(10).transpose(), b = w->motion.theta.row(300).transpose();
  const Eigen::VectorXd Fa = forward_kinematics(w->skeleton, a), Fb = forward_kinematics(w->skeleton, b);
  for (auto _ : state) benchmark::DoNotOptimize(geodesic_approx_distance(w->skeleton, a, b, Fa, Fb, 10));
}
BENCHMARK(BM_GeodesicApprox);
BENCHMARK(BM_GeodesicApprox_EndsKnown);

}  // namespace
