// The geodesic on real walking frames (subject 16, trial 16_15), N = 10, one
// thread: time per geodesic over random pairs (median, mean, 90th percentile,
// thread CPU time) for each solver, the solver iterations and the cost of one,
// gradient descent cut at k steps, the exact matrix over consecutive frames of
// a walk and a run cold and with warm-started rows (pairs/s), and
// geodesic-approx on one pair. Run from the repository root (or set POSEGEO_DATA).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "bench_data.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/measures/pairwise.hpp"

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
// First order, cut at k steps (the effort axis of the report's r(k)); the
// counters also give the mean ratio reached and the block-tridiagonal solver's.
void BM_Geodesic_GradientDescent(benchmark::State& state) {
  GeodesicOptions o = options(GeodesicSolver::GradientDescent);
  o.max_iterations = static_cast<int>(state.range(0));
  const Walk* w = walk();
  if (!w) return state.SkipWithError("CMU data not found (set POSEGEO_DATA)");
  double ratio = 0, converged_ratio = 0;
  for (const auto& [i, j] : w->pairs) {
    const Eigen::VectorXd a = w->motion.theta.row(i).transpose(), b = w->motion.theta.row(j).transpose();
    ratio += geodesic(w->skeleton, a, b, o).summary.ratio;
    converged_ratio += geodesic(w->skeleton, a, b).summary.ratio;
  }
  geodesics(state, o);
  state.counters["mean_ratio"] = ratio / static_cast<double>(w->pairs.size());
  state.counters["trust_region_ratio"] = converged_ratio / static_cast<double>(w->pairs.size());
  state.counters["pairs_per_s"] = 1e3 / state.counters["mean_ms"];
}
BENCHMARK(BM_Geodesic_BlockTridiagonal)->Unit(benchmark::kMillisecond)->Iterations(4);
BENCHMARK(BM_Geodesic_BlockTridiagonal_EveryStep)->Unit(benchmark::kMillisecond)->Iterations(4);
BENCHMARK(BM_Geodesic_BlockTridiagonal_Newton)->Unit(benchmark::kMillisecond)->Iterations(4);
BENCHMARK(BM_Geodesic_BlockTridiagonal_Limits)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Geodesic_Ceres_SparseNormalCholesky)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Geodesic_Ceres_DenseNormalCholesky)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Geodesic_GradientDescent)->Arg(5)->Arg(20)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(2);

// The exact matrix, one thread, over every 10th frame of the walk 16_15 and of
// the run 16_35 (12 Hz, 16 frames each: 496 pairs, most between the trials, as
// in reproduce --exact): from the line, and with warm-started rows.
void geodesic_matrix(benchmark::State& state, bool warm) {
  const Walk* w = walk();
  if (!w) return state.SkipWithError("CMU data not found (set POSEGEO_DATA)");
  static const Motion run = read_amc(bench::data_dir() + "/subjects/16/16_35.amc.gz", w->skeleton);
  RowMatrixXd frames(32, w->skeleton.dofs);
  for (int i = 0; i < 16; ++i) {
    frames.row(i) = w->motion.theta.row(10 * i);
    frames.row(16 + i) = run.theta.row(10 * i);
  }
  PairwiseOptions o;
  o.metric = Metric::Geodesic;
  o.threads = 1;
  o.geodesic_warm_start = warm;
  for (auto _ : state) benchmark::DoNotOptimize(pairwise_distances(w->skeleton, frames, o).sum());
  state.counters["pairs_per_s"] = benchmark::Counter(32.0 * 31 / 2 * state.iterations(), benchmark::Counter::kIsRate);
}
void BM_GeodesicMatrix_Cold(benchmark::State& s) { geodesic_matrix(s, false); }
void BM_GeodesicMatrix_WarmStart(benchmark::State& s) { geodesic_matrix(s, true); }
BENCHMARK(BM_GeodesicMatrix_Cold)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();
BENCHMARK(BM_GeodesicMatrix_WarmStart)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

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
