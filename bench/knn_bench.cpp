// Exact k-NN search (knn.hpp) on the shared CMU trials at 30 Hz (all 251 read
// onto subject 16's ASF, as `posegeo matrix --asf 16.asf` reads them: ~88,000
// frames), and the Euclidean stage it is built on: nanoflann's kd-tree against
// a blocked GEMM (‖x‖² + ‖y‖² − 2x·y, Eigen) and FAISS's IndexFlatL2 where
// installed, for the k nearest F(θ) (84 varying numbers of the 93) of a query.
//
// Counters: evaluated = measure evaluations / (query, row) pairs (the pruning
// rate); mismatches = neighbours or distance bits that differ from brute force.
//   build/bench/bench_knn --benchmark_filter=Stage      # nanoflann vs GEMM (vs FAISS)
//   build/bench/bench_knn --benchmark_filter=Graph/88   # the 88,000-frame graph
#include "posegeo/dataset/frame_selection.hpp"
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <nanoflann.hpp>
#include <string>
#include <vector>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/search/knn.hpp"
#include "posegeo/measures/pairwise.hpp"

#ifdef POSEGEO_HAVE_FAISS  // bench/CMakeLists.txt: when Debian's libfaiss-dev is installed
#include <faiss/IndexFlat.h>
#endif

namespace {

using namespace posegeo;

struct Cmu30 {
  Skeleton ref;
  RowMatrixXd theta;  // rows × 56
  std::vector<std::int64_t> trial, frame;
  int trials = 0, mapped = 0;
};

// Every manifest trial at 30 Hz on subject 16's skeleton (other subjects by bone name).
const Cmu30& cmu30() {
  static const Cmu30 db = [] {
    Cmu30 d;
    const std::string dir = find_data_dir();
    d.ref = read_asf(dir + "/subjects/16/16.asf");
    std::map<std::string, Skeleton> own;
    std::vector<RowMatrixXd> parts;
    Eigen::Index rows = 0;
    for (const ManifestEntry& e : read_manifest(dir)) {
      ++d.trials;
      try {
        Motion m;
        if (e.asf == "subjects/16/16.asf") {
          m = read_amc(dir + "/" + e.file, d.ref, e.fps);
        } else {
          auto it = own.find(e.asf);
          if (it == own.end()) it = own.emplace(e.asf, read_asf(dir + "/" + e.asf)).first;
          m = retarget(read_amc(dir + "/" + e.file, it->second, e.fps), it->second, d.ref);
        }
        FrameSelection at30;
        at30.fps = 30;
        const std::vector<int> keep = at30.apply(m.frames(), m.fps, e.file);
        RowMatrixXd part(static_cast<Eigen::Index>(keep.size()), d.ref.dofs);
        for (std::size_t i = 0; i < keep.size(); ++i) {
          part.row(static_cast<Eigen::Index>(i)) = m.theta.row(keep[i]);
          d.trial.push_back(d.mapped);
          d.frame.push_back(keep[i]);
        }
        rows += part.rows();
        parts.push_back(std::move(part));
        ++d.mapped;
      } catch (const std::exception& ex) {
        std::fprintf(stderr, "bench_knn: %s not read onto 16.asf: %s\n", e.trial.c_str(), ex.what());
      }
    }
    d.theta.resize(rows, d.ref.dofs);
    Eigen::Index at = 0;
    for (const RowMatrixXd& p : parts) {
      d.theta.middleRows(at, p.rows()) = p;
      at += p.rows();
    }
    std::fprintf(stderr, "bench_knn: %d of %d trials on 16.asf, %lld frames at 30 Hz\n", d.mapped, d.trials,
                 static_cast<long long>(d.theta.rows()));
    return d;
  }();
  return db;
}

// F(θ) of the database, the columns that vary only.
const RowMatrixXd& cmu30_F() {
  static const RowMatrixXd F = [] {
    const Cmu30& d = cmu30();
    RowMatrixXd all(d.theta.rows(), 3 * d.ref.points());
    forward_kinematics_batch(d.ref, d.theta, all);
    std::vector<int> keep;
    for (int c = 0; c < all.cols(); ++c)
      if ((all.col(c).array() != all(0, c)).any()) keep.push_back(c);
    RowMatrixXd out(all.rows(), static_cast<Eigen::Index>(keep.size()));
    for (std::size_t k = 0; k < keep.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = all.col(keep[k]);
    return out;
  }();
  return F;
}

constexpr int kStageQueries = 256, kK = 10;

std::vector<Eigen::Index> stage_queries(Eigen::Index n) {
  std::vector<Eigen::Index> q;
  for (int i = 0; i < kStageQueries; ++i) q.push_back(static_cast<Eigen::Index>((i * 7919LL) % n));
  return q;
}

// ---- Euclidean stage: k nearest F rows of a query (the query's own row included) ----

struct FData {
  const RowMatrixXd& x;
  std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(x.rows()); }
  double kdtree_get_pt(std::uint32_t i, std::size_t d) const { return x(i, static_cast<Eigen::Index>(d)); }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using FTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Adaptor<double, FData, double, std::uint32_t>, FData,
                                                   -1, std::uint32_t>;

void BM_StageNanoflannBuild(benchmark::State& state) {
  const RowMatrixXd& F = cmu30_F();
  const FData data{F};
  for (auto _ : state) {
    FTree tree(static_cast<int>(F.cols()), data, nanoflann::KDTreeSingleIndexAdaptorParams(state.range(0)));
    benchmark::DoNotOptimize(&tree);
  }
  state.counters["rows"] = static_cast<double>(F.rows());
}
BENCHMARK(BM_StageNanoflannBuild)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_StageNanoflann(benchmark::State& state) {
  const RowMatrixXd& F = cmu30_F();
  const FData data{F};
  const FTree tree(static_cast<int>(F.cols()), data, nanoflann::KDTreeSingleIndexAdaptorParams(state.range(0)));
  const auto qs = stage_queries(F.rows());
  std::vector<std::uint32_t> idx(kK);
  std::vector<double> dist(kK);
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Index q = qs[i++ % qs.size()];
    tree.knnSearch(F.row(q).data(), kK, idx.data(), dist.data());
    benchmark::DoNotOptimize(idx.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));  // queries
}
BENCHMARK(BM_StageNanoflann)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// A block of B queries against all rows: one GEMM (B × n), then a partial sort per query.
void BM_StageGemm(benchmark::State& state) {
  const RowMatrixXd& F = cmu30_F();
  const Eigen::VectorXd norms = F.rowwise().squaredNorm();
  const auto qs = stage_queries(F.rows());
  const int B = static_cast<int>(state.range(0));
  RowMatrixXd Q(B, F.cols());
  Eigen::MatrixXd G(F.rows(), B);
  std::vector<std::pair<double, Eigen::Index>> cand(static_cast<std::size_t>(F.rows()));
  std::size_t at = 0;
  for (auto _ : state) {
    for (int b = 0; b < B; ++b) Q.row(b) = F.row(qs[(at + b) % qs.size()]);
    at += B;
    G.noalias() = F * Q.transpose();  // n × B
    for (int b = 0; b < B; ++b) {
      const double qn = Q.row(b).squaredNorm();
      for (Eigen::Index j = 0; j < F.rows(); ++j) cand[j] = {norms[j] + qn - 2 * G(j, b), j};
      std::nth_element(cand.begin(), cand.begin() + kK, cand.end());
      std::sort(cand.begin(), cand.begin() + kK);
      benchmark::DoNotOptimize(cand.data());
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * B);  // queries
}
BENCHMARK(BM_StageGemm)->Arg(1)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(1.0);

#ifdef POSEGEO_HAVE_FAISS
void BM_StageFaissFlat(benchmark::State& state) {
  const RowMatrixXd& F = cmu30_F();
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Ff = F.cast<float>();
  faiss::IndexFlatL2 index(static_cast<faiss::Index::idx_t>(F.cols()));
  index.add(Ff.rows(), Ff.data());
  const auto qs = stage_queries(F.rows());
  const int B = static_cast<int>(state.range(0));
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Q(B, F.cols());
  std::vector<float> dist(static_cast<std::size_t>(B) * kK);
  std::vector<faiss::Index::idx_t> idx(static_cast<std::size_t>(B) * kK);
  std::size_t at = 0;
  for (auto _ : state) {
    for (int b = 0; b < B; ++b) Q.row(b) = Ff.row(qs[(at + b) % qs.size()]);
    at += B;
    index.search(B, Q.data(), kK, dist.data(), idx.data());
    benchmark::DoNotOptimize(idx.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * B);
}
BENCHMARK(BM_StageFaissFlat)->Arg(1)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(1.0);
#endif

// ---- exact k-NN ----

Metric metric_arg(std::int64_t m) { return all_metrics()[static_cast<std::size_t>(m)]; }

// One query (a database row, itself excluded by its trial) against all rows, one thread.
void BM_KnnQuery(benchmark::State& state) {
  const Cmu30& d = cmu30();
  const Metric metric = metric_arg(state.range(0));
  const KnnIndex index(d.ref, d.theta, metric);
  KnnOptions o;
  o.metric = metric;
  o.k = static_cast<int>(state.range(1));
  o.threads = 1;
  const bool exclude = state.range(2) != 0;  // the query's own trial excluded (leave-one-out)
  if (exclude) o.groups = d.trial;
  const auto qs = stage_queries(d.theta.rows());
  // The first search builds the kd-tree and the database's pair tables (once per
  // index): not a query's cost.
  if (exclude) o.query_groups = {d.trial[static_cast<std::size_t>(qs[0])]};
  index.search(d.theta.middleRows(qs[0], 1), o);
  std::size_t i = 0, evaluated = 0;
  for (auto _ : state) {
    const Eigen::Index q = qs[i++ % qs.size()];
    if (exclude) o.query_groups = {d.trial[static_cast<std::size_t>(q)]};
    const KnnResult r = index.search(d.theta.middleRows(q, 1), o);
    evaluated += r.pairs_evaluated;
  }
  state.counters["evals_per_query"] = static_cast<double>(evaluated) / static_cast<double>(state.iterations());
  state.SetLabel(std::string(metric_name(metric)));
}
BENCHMARK(BM_KnnQuery)->Args({3, 10, 1})->Args({3, 1, 1})->Args({3, 10, 0})->Unit(benchmark::kMillisecond)->MinTime(2.0);

// 100 queries (database rows, own trial excluded) under the exact geodesic, N = 10, 2 threads.
void BM_KnnGeodesicQueries(benchmark::State& state) {
  const Cmu30& d = cmu30();
  const KnnIndex index(d.ref, d.theta, Metric::Geodesic);
  KnnOptions o;
  o.metric = Metric::Geodesic;
  o.k = static_cast<int>(state.range(0));
  o.threads = 2;
  o.groups = d.trial;
  RowMatrixXd q(100, d.ref.dofs);
  o.query_groups.clear();
  for (int i = 0; i < 100; ++i) {
    const Eigen::Index r = (i * 7919LL) % d.theta.rows();
    q.row(i) = d.theta.row(r);
    o.query_groups.push_back(d.trial[static_cast<std::size_t>(r)]);
  }
  KnnResult r;
  for (auto _ : state) r = index.search(q, o);
  state.counters["evaluated"] = static_cast<double>(r.pairs_evaluated) / static_cast<double>(r.pairs_total);
  state.counters["evals_per_query"] = static_cast<double>(r.pairs_evaluated) / 100.0;
}
BENCHMARK(BM_KnnGeodesicQueries)->Arg(10)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// k-NN graph of the first n rows (n = 0: all), 2 threads (index build included).
void BM_KnnGraph(benchmark::State& state) {
  const Cmu30& d = cmu30();
  const Eigen::Index n = state.range(0) > 0 ? std::min<Eigen::Index>(state.range(0), d.theta.rows()) : d.theta.rows();
  const Metric metric = metric_arg(state.range(1));
  KnnOptions o;
  o.metric = metric;
  o.k = static_cast<int>(state.range(2));
  o.threads = 2;
  KnnResult r;
  for (auto _ : state) r = knn_graph(d.ref, d.theta.topRows(n), o);
  state.counters["rows"] = static_cast<double>(n);
  state.counters["evaluated"] = static_cast<double>(r.pairs_evaluated) / static_cast<double>(r.pairs_total);
  state.counters["evals_per_query"] = static_cast<double>(r.pairs_evaluated) / static_cast<double>(n);
  state.SetLabel(std::string(metric_name(metric)));
}
// Pruning rates on 20,000 rows: angle, position, spheres, geodesic-approx; k = 1, 10.
BENCHMARK(BM_KnnGraph)
    ->ArgsProduct({{20000}, {0, 1, 2, 3}, {1, 10}})
    ->Args({0, 3, 10})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// Brute force on the first n rows: the geodesic-approx matrix (2 threads), timed;
// then (untimed) its k = 10 neighbours against knn_graph's, bit for bit.
void BM_MatrixBruteForce(benchmark::State& state) {
  const Cmu30& d = cmu30();
  const Eigen::Index n = std::min<Eigen::Index>(state.range(0), d.theta.rows());
  PairwiseOptions po;
  po.metric = Metric::GeodesicApprox;
  po.threads = 2;
  Eigen::MatrixXd D(n, n);
  for (auto _ : state) pairwise_distances_into(d.ref, d.theta.topRows(n), D, po);
  KnnOptions o;
  o.k = 10;
  o.threads = 2;
  const KnnResult r = knn_graph(d.ref, d.theta.topRows(n), o);
  std::size_t mismatches = 0;
  std::vector<std::pair<double, Eigen::Index>> row(static_cast<std::size_t>(n));
  for (Eigen::Index q = 0; q < n; ++q) {
    for (Eigen::Index j = 0; j < n; ++j) row[j] = {j == q ? std::numeric_limits<double>::infinity() : D(j, q), j};
    std::partial_sort(row.begin(), row.begin() + 10, row.end());
    for (int i = 0; i < 10; ++i)
      mismatches += row[i].second != r.indices(q, i) || row[i].first != r.distances(q, i);
  }
  state.counters["rows"] = static_cast<double>(n);
  state.counters["mismatches"] = static_cast<double>(mismatches);
}
BENCHMARK(BM_MatrixBruteForce)->Arg(20000)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
