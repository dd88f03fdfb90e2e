// Speed of the learn/stats layer at the sizes the experiments use.
#include <cmath>
#include <benchmark/benchmark.h>

#include <random>

#include "posegeo/learn/mds.hpp"
#include "posegeo/learn/medoid_shift.hpp"
#include "posegeo/learn/silhouette.hpp"
#include "posegeo/stats/mann_whitney.hpp"

namespace {

// Euclidean distances of n points in R^d drawn around `clusters` centres.
Eigen::MatrixXd distances(int n, int d = 8, int clusters = 4, unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd C(clusters, d), X(n, d);
  for (int c = 0; c < clusters; ++c)
    for (int j = 0; j < d; ++j) C(c, j) = 4 * g(rng);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) X(i, j) = C(i % clusters, j) + g(rng);
  Eigen::MatrixXd D(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) D(i, j) = (X.row(i) - X.row(j)).norm();
  return D;
}

void BM_MedoidShift(benchmark::State& state) {
  const Eigen::MatrixXd D = distances(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(posegeo::medoid_shift(D, 2.0));
}
BENCHMARK(BM_MedoidShift)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_BandwidthForClusters(benchmark::State& state) {
  const Eigen::MatrixXd D = distances(static_cast<int>(state.range(0)));
  int steps = 0;
  for (auto _ : state) {
    auto s = posegeo::bandwidth_for_clusters(D, 4);
    steps = s ? s->steps : -1;
    benchmark::DoNotOptimize(s);
  }
  state.counters["steps"] = steps;
}
BENCHMARK(BM_BandwidthForClusters)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_ClassicalMds(benchmark::State& state) {
  const Eigen::MatrixXd D = distances(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(posegeo::classical_mds(D, 2));
}
BENCHMARK(BM_ClassicalMds)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

// Non-Euclidean (D^0.8): the large-n share falls back to the dense eigensolve.
void BM_FirstComponentShareNonEuclidean(benchmark::State& state) {
  const Eigen::MatrixXd D = distances(static_cast<int>(state.range(0))).unaryExpr([](double d) { return std::pow(d, 0.8); });
  for (auto _ : state) benchmark::DoNotOptimize(posegeo::first_component_share(D));
}
BENCHMARK(BM_FirstComponentShareNonEuclidean)->Arg(500)->Arg(1100)->Unit(benchmark::kMillisecond);

void BM_Silhouette(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  const Eigen::MatrixXd D = distances(n);
  std::vector<int> labels(n);
  for (int i = 0; i < n; ++i) labels[i] = i % 4;
  for (auto _ : state) benchmark::DoNotOptimize(posegeo::silhouette_score(D, labels));
}
BENCHMARK(BM_Silhouette)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_MannWhitney(benchmark::State& state) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  std::vector<double> x(251), y(251);
  for (double& v : x) v = g(rng);
  for (double& v : y) v = g(rng) + 0.2;
  for (auto _ : state) benchmark::DoNotOptimize(posegeo::mann_whitney_u(x, y));
}
BENCHMARK(BM_MannWhitney);

}  // namespace
