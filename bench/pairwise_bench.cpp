// Distance matrices (pairwise.hpp) on subject 16's walking frames, with the
// references they are judged against: the scalar single-pair loop, the
// machine's write bandwidth (for the n × n float64 output) and its FMA peak.
// Items are pairs; bytes are the output's n²·8. Results: bench/README.md.
// Besides wall-clock rates, "…/core-s" counters divide by the process CPU time
// (all threads): the per-core rate, which a machine shared with other jobs
// does not distort the way it distorts wall-clock time.
//
//   build-*/bench/bench_pairwise --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "measures/line_kernel.hpp"
#include "bench_data.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/measures/pairwise.hpp"

namespace {

using posegeo::Metric;
using posegeo::RowMatrixXd;

const posegeo::Skeleton& skeleton() {
  static const posegeo::Skeleton s = posegeo::read_asf(posegeo::bench::data_dir() + "/subjects/16/16.asf");
  return s;
}

// n frames of subject 16's walks (16_15 first, then 16_11…16_34), every
// `step`-th frame (step 10 = 12 Hz of the 120 Hz capture), trial after trial.
RowMatrixXd walking(int n, int step) {
  static const std::vector<std::string> trials = [] {
    std::vector<std::string> t{"16_15"};
    for (int k = 11; k <= 34; ++k)
      if (k != 15) t.push_back("16_" + std::to_string(k));
    t.push_back("16_47");
    t.push_back("16_58");
    return t;
  }();
  RowMatrixXd out(n, skeleton().dofs);
  int row = 0;
  for (int pass = 0; row < n; ++pass)
    for (const std::string& trial : trials) {
      const posegeo::Motion m =
          posegeo::read_amc(posegeo::bench::data_dir() + "/subjects/16/" + trial + ".amc.gz", skeleton());
      for (int f = pass; f < m.frames() && row < n; f += step) out.row(row++) = m.theta.row(f);
      if (row == n) break;
    }
  return out;
}

const RowMatrixXd& frames(int n, int step) {
  static std::vector<std::pair<std::pair<int, int>, RowMatrixXd>> cache;
  for (const auto& [key, m] : cache)
    if (key == std::make_pair(n, step)) return m;
  cache.emplace_back(std::make_pair(n, step), walking(n, step));
  return cache.back().second;
}

double pairs_of(int n) { return 0.5 * n * (n - 1.0); }

double process_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Sets `name` = amount / (process CPU seconds since `cpu0`).
void per_core(benchmark::State& state, const char* name, double amount, double cpu0) {
  state.counters[name] = amount / (process_cpu_seconds() - cpu0);
}

// The matrix into a reused output (no page faults): args n, threads.
void matrix_into(benchmark::State& state, Metric metric, int step) {
  const int n = static_cast<int>(state.range(0));
  const RowMatrixXd& t = frames(n, step);
  posegeo::PairwiseOptions o;
  o.metric = metric;
  o.threads = static_cast<int>(state.range(1));
  Eigen::MatrixXd out(n, n);
  out.setZero();
  posegeo::pairwise_distances_into(skeleton(), t, out, o);  // warm the scratch memory
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    posegeo::pairwise_distances_into(skeleton(), t, out, o);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  per_core(state, "pairs/core-s", state.iterations() * pairs_of(n), cpu0);
  per_core(state, "GB/core-s", state.iterations() * 8e-9 * n * n, cpu0);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * pairs_of(n)));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * 8.0 * n * n));
  state.counters["pairs/s"] = benchmark::Counter(state.iterations() * pairs_of(n), benchmark::Counter::kIsRate);
}

void BM_GeodesicApproxMatrix(benchmark::State& state) {
  matrix_into(state, Metric::GeodesicApprox, 10);
  const auto plan = posegeo::detail::make_line_plan(skeleton());
  const double flops = posegeo::detail::line_flops(plan).per_pair(10);
  state.counters["flop/pair"] = flops;
  state.counters["GFLOP/core-s"] = state.counters["pairs/core-s"].value * flops * 1e-9;
  state.counters["GFLOP/s"] =
      benchmark::Counter(state.iterations() * pairs_of(static_cast<int>(state.range(0))) * flops * 1e-9,
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GeodesicApproxMatrix)->Args({1000, 1})->Args({1000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AngleMatrix(benchmark::State& state) { matrix_into(state, Metric::Angle, 3); }
BENCHMARK(BM_AngleMatrix)->Args({4000, 1})->Args({4000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PositionMatrix(benchmark::State& state) { matrix_into(state, Metric::Position, 3); }
BENCHMARK(BM_PositionMatrix)->Args({4000, 1})->Args({4000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SpheresMatrix(benchmark::State& state) { matrix_into(state, Metric::Spheres, 3); }
BENCHMARK(BM_SpheresMatrix)->Args({2000, 1})->Args({2000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// The by-value API: a fresh n × n matrix per call, page faults included.
void BM_AngleMatrixFresh(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const RowMatrixXd& t = frames(n, 3);
  posegeo::PairwiseOptions o;
  o.metric = Metric::Angle;
  o.threads = static_cast<int>(state.range(1));
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    Eigen::MatrixXd D = posegeo::pairwise_distances(skeleton(), t, o);
    benchmark::DoNotOptimize(D.data());
  }
  per_core(state, "pairs/core-s", state.iterations() * pairs_of(n), cpu0);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * pairs_of(n)));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * 8.0 * n * n));
}
BENCHMARK(BM_AngleMatrixFresh)->Args({4000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// The reference: the scalar measure in a loop over the pairs of 200 frames
// (19 900 pairs), one thread.
void scalar_loop(benchmark::State& state, Metric metric) {
  const int n = 200;
  const RowMatrixXd& t = frames(1000, 10);
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    double sum = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        sum += posegeo::distance(skeleton(), metric, t.row(i).transpose(), t.row(j).transpose());
    benchmark::DoNotOptimize(sum);
  }
  per_core(state, "pairs/core-s", state.iterations() * pairs_of(n), cpu0);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * pairs_of(n)));
  state.counters["pairs/s"] = benchmark::Counter(state.iterations() * pairs_of(n), benchmark::Counter::kIsRate);
}
void BM_GeodesicApproxScalarLoop(benchmark::State& state) { scalar_loop(state, Metric::GeodesicApprox); }
BENCHMARK(BM_GeodesicApproxScalarLoop)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_SpheresScalarLoop(benchmark::State& state) { scalar_loop(state, Metric::Spheres); }
BENCHMARK(BM_SpheresScalarLoop)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_PositionScalarLoop(benchmark::State& state) { scalar_loop(state, Metric::Position); }
BENCHMARK(BM_PositionScalarLoop)->Unit(benchmark::kMillisecond)->UseRealTime();

// geodesic (Ceres per pair): 20 frames, 190 pairs.
void BM_GeodesicMatrix(benchmark::State& state) {
  const RowMatrixXd t = frames(1000, 10).topRows(20);
  posegeo::PairwiseOptions o;
  o.metric = Metric::Geodesic;
  o.threads = static_cast<int>(state.range(0));
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) benchmark::DoNotOptimize(posegeo::pairwise_distances(skeleton(), t, o).data());
  per_core(state, "pairs/core-s", state.iterations() * pairs_of(20), cpu0);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * pairs_of(20)));
}
BENCHMARK(BM_GeodesicMatrix)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Write bandwidth: filling an already-faulted buffer of n² doubles (n = 4000,
// 128 MB) on `threads` threads, with std::fill and with memset; and the first
// touch of fresh memory (page faults), which a by-value n × n result pays.
void BM_WriteBandwidth(benchmark::State& state) {
  const std::size_t count = 4000ull * 4000ull;
  const int threads = static_cast<int>(state.range(0));
  const bool use_memset = state.range(1) != 0;
  std::unique_ptr<double[]> buf(new double[count]);
  std::fill(buf.get(), buf.get() + count, 0.0);
  double value = 1.0;
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
#pragma omp parallel num_threads(threads)
    {
      const std::size_t part = count / omp_get_num_threads(), k = omp_get_thread_num();
      double* p = buf.get() + k * part;
      const std::size_t len = k + 1 == static_cast<std::size_t>(omp_get_num_threads()) ? count - k * part : part;
      if (use_memset)
        std::memset(p, static_cast<int>(value), len * sizeof(double));
      else
        std::fill(p, p + len, value);
    }
    value += 1;
    benchmark::ClobberMemory();
  }
  per_core(state, "GB/core-s", state.iterations() * 8e-9 * count, cpu0);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * 8.0 * count));
  state.SetLabel(use_memset ? "memset" : "std::fill");
}
BENCHMARK(BM_WriteBandwidth)->Args({1, 0})->Args({2, 0})->Args({1, 1})->Args({2, 1})->UseRealTime();

void BM_FirstTouch(benchmark::State& state) {
  const std::size_t count = 4000ull * 4000ull;
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    std::unique_ptr<double[]> buf(new double[count]);
    std::fill(buf.get(), buf.get() + count, 1.0);
    benchmark::DoNotOptimize(buf.get());
    benchmark::ClobberMemory();
  }
  per_core(state, "GB/core-s", state.iterations() * 8e-9 * count, cpu0);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * 8.0 * count));
}
BENCHMARK(BM_FirstTouch)->Unit(benchmark::kMillisecond)->UseRealTime();

// FMA peak of one core: 12 independent chains of 8-lane FMAs.
void BM_FmaPeak(benchmark::State& state) {
  typedef double vd __attribute__((vector_size(64)));
  vd acc[12];
  for (int i = 0; i < 12; ++i) acc[i] = vd{} + (1.0 + i * 1e-3);
  const vd b = vd{} + 0.999999, c = vd{} + 1e-7;
  const long reps = 10000000;
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    for (long r = 0; r < reps; ++r) {
      for (int i = 0; i < 12; ++i) acc[i] = acc[i] * b + c;  // fused where the target has FMA
    }
  }
  double sum = 0;
  for (int i = 0; i < 12; ++i) sum += acc[i][0];
  benchmark::DoNotOptimize(sum);
  per_core(state, "GFLOP/core-s", state.iterations() * reps * 12.0 * 8 * 2 * 1e-9, cpu0);
  state.counters["GFLOP/s"] =
      benchmark::Counter(state.iterations() * reps * 12.0 * 8 * 2 * 1e-9, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FmaPeak)->UseRealTime();

// The angle kernel's instruction mix at peak: per FMA one independent subtract (the
// difference x − y). If the core has adders beside its FMA units, FMA/s stays at
// BM_FmaPeak's; if the subtracts share the FMA units, it halves. This decides the
// arithmetic bound of the direct-difference matrices (bench/README.md).
void BM_FmaPlusSubPeak(benchmark::State& state) {
  typedef double vd __attribute__((vector_size(64)));
  vd acc[12], dif[12];
  for (int i = 0; i < 12; ++i) acc[i] = vd{} + (1.0 + i * 1e-3), dif[i] = vd{} + (2.0 + i * 1e-3);
  const vd b = vd{} + 0.999999, c = vd{} + 1e-7;
  const long reps = 10000000;
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    for (long r = 0; r < reps; ++r) {
      for (int i = 0; i < 12; ++i) {
        acc[i] = acc[i] * b + c;
        dif[i] = dif[i] - c;
      }
    }
  }
  double sum = 0;
  for (int i = 0; i < 12; ++i) sum += acc[i][0] + dif[i][0];
  benchmark::DoNotOptimize(sum);
  // Counted as the FMAs' flops alone, to compare with BM_FmaPeak.
  per_core(state, "GFLOP/core-s", state.iterations() * reps * 12.0 * 8 * 2 * 1e-9, cpu0);
  state.counters["GFLOP/s"] =
      benchmark::Counter(state.iterations() * reps * 12.0 * 8 * 2 * 1e-9, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FmaPlusSubPeak)->UseRealTime();

}  // namespace
