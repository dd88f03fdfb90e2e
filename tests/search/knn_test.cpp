// Exact k-NN (knn.hpp) against brute force on the distance matrix
// (pairwise_distances / cross_distances): the same rows, the same distances bit
// for bit, for every measure, k = 1 and 10, with and without exclusions; the same
// bits for any thread count; the §3.3 leave-one-trial-out 1-NN classification
// through knn equal to the matrix path's.
#include "posegeo/search/knn.hpp"
#include "search/knn_index_access.hpp"

#include <gtest/gtest.h>

#include "posegeo/dataset/frame_selection.hpp"

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "cmu_data.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/learn/nearest_neighbour.hpp"
#include "posegeo/measures/pairwise.hpp"

namespace posegeo {
namespace {

const Skeleton& cmu16() {
  static const Skeleton s = read_asf(test::cmu("subjects/16/16.asf"));
  return s;
}

// Rows drawn at random from a few trials of subject 16 (walks, runs, jumps),
// with each row's trial and frame index; `dup` rows are repeated (exact ties).
struct Db {
  RowMatrixXd theta;
  std::vector<std::int64_t> trial, frame;
};

Db random_db(int n, unsigned seed, int dup = 0) {
  static const std::vector<Motion> motions = [] {
    std::vector<Motion> m;
    for (const char* t : {"16_15", "16_35", "16_01", "16_21"})
      m.push_back(read_amc(test::cmu(std::string("subjects/16/") + t + ".amc.gz"), cmu16()));
    return m;
  }();
  std::mt19937 rng(seed);
  Db db;
  db.theta.resize(n, cmu16().dofs);
  for (int i = 0; i < n; ++i) {
    const int t = static_cast<int>(rng() % motions.size());
    // Clustered frames (consecutive runs of 4) so windows matter.
    const int f = static_cast<int>((rng() % (motions[t].frames() / 4)) * 4 + (i % 4));
    db.theta.row(i) = motions[t].theta.row(f);
    db.trial.push_back(t);
    db.frame.push_back(f);
  }
  for (int d = 0; d < dup && d + 1 < n; ++d) {
    db.theta.row(n - 1 - d) = db.theta.row(d);
    db.trial[n - 1 - d] = db.trial[d];
    db.frame[n - 1 - d] = db.frame[d];
  }
  return db;
}

struct Brute {
  std::vector<std::vector<std::int64_t>> idx;
  std::vector<std::vector<double>> dist;
};

// k smallest (D(q, j), j) over the allowed j.
Brute brute(const Eigen::MatrixXd& D, int k, const std::function<bool(int, int)>& excluded) {
  Brute b;
  for (int q = 0; q < D.rows(); ++q) {
    std::vector<std::pair<double, int>> c;
    for (int j = 0; j < D.cols(); ++j)
      if (!excluded(q, j)) c.emplace_back(D(q, j), j);
    std::sort(c.begin(), c.end());
    c.resize(k);
    b.idx.emplace_back();
    b.dist.emplace_back();
    for (auto& [d, j] : c) {
      b.idx.back().push_back(j);
      b.dist.back().push_back(d);
    }
  }
  return b;
}

void expect_same(const KnnResult& r, const Brute& b, const std::string& what) {
  ASSERT_EQ(r.indices.rows(), static_cast<Eigen::Index>(b.idx.size())) << what;
  for (Eigen::Index q = 0; q < r.indices.rows(); ++q)
    for (Eigen::Index i = 0; i < r.indices.cols(); ++i) {
      ASSERT_EQ(r.indices(q, i), b.idx[q][i]) << what << " query " << q << " rank " << i;
      // Bit for bit: EXPECT_EQ on doubles is exact.
      ASSERT_EQ(r.distances(q, i), b.dist[q][i]) << what << " query " << q << " rank " << i;
    }
}

struct Case {
  Metric metric;
  int n;
};

class KnnBrute : public ::testing::TestWithParam<Case> {};

TEST_P(KnnBrute, GraphEqualsMatrixWithAndWithoutExclusions) {
  const auto [metric, n] = GetParam();
  const Db db = random_db(n, 7 + static_cast<unsigned>(metric), 3);
  PairwiseOptions po;
  po.metric = metric;
  const Eigen::MatrixXd D = pairwise_distances(cmu16(), db.theta, po);
  for (int k : {1, 10}) {
    KnnOptions o;
    o.metric = metric;
    o.k = k;
    o.threads = 2;
    {
      const KnnResult r = knn_graph(cmu16(), db.theta, o);
      expect_same(r, brute(D, k, [](int q, int j) { return q == j; }), "graph k=" + std::to_string(k));
      EXPECT_EQ(r.pairs_total, static_cast<std::size_t>(n) * (n - 1));
      EXPECT_GE(r.pairs_evaluated, static_cast<std::size_t>(n) * k);
      EXPECT_LE(r.pairs_evaluated, r.pairs_total);
    }
    o.groups = db.trial;
    {
      const KnnResult r = knn_graph(cmu16(), db.theta, o);
      expect_same(r, brute(D, k, [&](int q, int j) { return db.trial[q] == db.trial[j]; }),
                  "exclude-trial k=" + std::to_string(k));
    }
    o.frames = db.frame;
    o.window = 6;
    {
      const KnnResult r = knn_graph(cmu16(), db.theta, o);
      expect_same(r,
                  brute(D, k,
                        [&](int q, int j) {
                          return q == j || (db.trial[q] == db.trial[j] && std::llabs(db.frame[q] - db.frame[j]) <= 6);
                        }),
                  "exclude-window k=" + std::to_string(k));
    }
  }
}

TEST_P(KnnBrute, QueriesEqualCrossDistances) {
  const auto [metric, n] = GetParam();
  const Db db = random_db(n, 100 + static_cast<unsigned>(metric));
  const Db qs = random_db(std::max(8, n / 5), 200 + static_cast<unsigned>(metric));
  PairwiseOptions po;
  po.metric = metric;
  const Eigen::MatrixXd D = cross_distances(cmu16(), qs.theta, db.theta, po);
  for (int k : {1, 10}) {
    KnnOptions o;
    o.metric = metric;
    o.k = k;
    const KnnResult r = knn_search(cmu16(), db.theta, qs.theta, o);
    expect_same(r, brute(D, k, [](int, int) { return false; }), "search k=" + std::to_string(k));
    o.groups = db.trial;
    o.query_groups = qs.trial;
    const KnnResult e = knn_search(cmu16(), db.theta, qs.theta, o);
    expect_same(e, brute(D, k, [&](int q, int j) { return qs.trial[q] == db.trial[j]; }),
                "search exclude-trial k=" + std::to_string(k));
  }
}

INSTANTIATE_TEST_SUITE_P(Measures, KnnBrute,
                         ::testing::Values(Case{Metric::Angle, 300}, Case{Metric::Position, 300},
                                           Case{Metric::Spheres, 300}, Case{Metric::GeodesicApprox, 300},
                                           Case{Metric::Geodesic, 36}),
                         [](const auto& info) {
                           std::string name(metric_name(info.param.metric));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(Knn, SameBitsForAnyThreadCount) {
  const Db db = random_db(400, 11, 2);
  KnnOptions o;
  o.k = 10;
  o.metric = Metric::GeodesicApprox;
  o.threads = 1;
  const KnnResult one = knn_graph(cmu16(), db.theta, o);
  for (int t : {2, 3}) {
    o.threads = t;
    const KnnResult r = knn_graph(cmu16(), db.theta, o);
    EXPECT_EQ(r.indices, one.indices);
    EXPECT_TRUE((r.distances.array() == one.distances.array()).all());
    EXPECT_EQ(r.pairs_evaluated, one.pairs_evaluated);
  }
}

// Rows of a graph computed in slices (as the MPI driver splits it over ranks) are
// the whole graph's rows, bit for bit: slices below and above the dense stage's
// batch size, with and without exclusions, and clipped at the end.
TEST(Knn, GraphSlicesAreTheWholeGraphsRows) {
  const Db db = random_db(300, 12, 3);
  for (const bool exclude : {false, true}) {
    KnnOptions o;
    o.k = 5;
    o.metric = Metric::GeodesicApprox;
    o.threads = 2;
    if (exclude) {
      o.groups = db.trial;
      o.frames = db.frame;
      o.window = 4;
    }
    const KnnIndex index(cmu16(), db.theta, o.metric);
    const KnnResult whole = index.graph(o);
    for (const Eigen::Index step : {7, 100, 130}) {
      for (Eigen::Index first = 0; first < 300; first += step) {
        const KnnResult part = detail::KnnIndexAccess::graph_rows(index, o, first, step);
        const Eigen::Index rows = std::min<Eigen::Index>(step, 300 - first);
        ASSERT_EQ(part.indices.rows(), rows);
        EXPECT_EQ(part.indices, whole.indices.middleRows(first, rows)) << first << " " << step;
        EXPECT_TRUE((part.distances.array() == whole.distances.middleRows(first, rows).array()).all());
        EXPECT_EQ(part.pairs_total, static_cast<std::size_t>(rows) * 299);
      }
    }
    EXPECT_EQ(detail::KnnIndexAccess::graph_rows(index, o, 300, 5).indices.rows(), 0);
    EXPECT_THROW(detail::KnnIndexAccess::graph_rows(index, o, 301, 5), UsageError);
  }
}

TEST(Knn, PrunesMostPairsUnderGeodesicApprox) {
  // Not a speed test: a property of the bound (evaluations ≪ pairs).
  const Db db = random_db(1000, 5);
  KnnOptions o;
  o.k = 10;
  const KnnResult r = knn_graph(cmu16(), db.theta, o);
  EXPECT_LT(r.pairs_evaluated * 5, r.pairs_total);
}

TEST(Knn, ProgressAndErrors) {
  const Db db = random_db(50, 3);
  KnnOptions o;
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  o.progress = [&](std::size_t d, std::size_t all) { calls.emplace_back(d, all); };
  knn_graph(cmu16(), db.theta, o);
  ASSERT_GE(calls.size(), 2u);
  EXPECT_EQ(calls.front(), std::make_pair(std::size_t{0}, std::size_t{50}));
  EXPECT_EQ(calls.back(), std::make_pair(std::size_t{50}, std::size_t{50}));
  o.progress = {};
  o.k = 50;  // 49 candidates per row
  EXPECT_THROW(knn_graph(cmu16(), db.theta, o), UsageError);
  o.k = 0;
  EXPECT_THROW(knn_graph(cmu16(), db.theta, o), UsageError);
  o.k = 3;
  o.groups = {1, 2};
  EXPECT_THROW(knn_graph(cmu16(), db.theta, o), UsageError);
  o.groups.assign(50, 0);  // every row in one group: no candidates
  EXPECT_THROW(knn_graph(cmu16(), db.theta, o), UsageError);
  o.groups.clear();
  o.segments = 0;
  EXPECT_THROW(knn_graph(cmu16(), db.theta, o), UsageError);
  o.segments = 10;
  RowMatrixXd bad = db.theta;
  bad(4, 2) = std::nan("");
  EXPECT_THROW(knn_graph(cmu16(), bad, o), UsageError);
  EXPECT_THROW(knn_search(cmu16(), db.theta, db.theta.leftCols(5), o), UsageError);
}

// §3.3 (experiments/classification.cpp): leave one trial out, each frame takes the
// class of its nearest frame among the other trials. Through knn (k = 1, the
// query's trial excluded) the chosen rows are exactly nearest_neighbours' on
// the matrix, for both measures of the paper.
TEST(Knn, LeaveOneTrialOutClassificationEqualsMatrixPath) {
  struct T {
    const char* subject;
    const char* trial;
    int cls;
  };
  const std::vector<T> trials = {{"16", "16_15", 0}, {"16", "16_16", 0}, {"16", "16_35", 1}, {"16", "16_36", 1},
                                 {"16", "16_21", 0}, {"16", "16_45", 1}};
  RowMatrixXd theta(0, cmu16().dofs);
  std::vector<std::int64_t> trial_of;
  std::vector<int> cls;
  for (std::size_t t = 0; t < trials.size(); ++t) {
    const Motion m = read_amc(test::cmu(std::string("subjects/") + trials[t].subject + "/" + trials[t].trial + ".amc.gz"),
                              cmu16());
    FrameSelection every10;
    every10.stride = 10;
    const std::vector<int> keep = every10.apply(m.frames(), m.fps, m.source);
    const Eigen::Index at = theta.rows();
    theta.conservativeResize(at + static_cast<Eigen::Index>(keep.size()), Eigen::NoChange);
    for (std::size_t i = 0; i < keep.size(); ++i) {
      theta.row(at + static_cast<Eigen::Index>(i)) = m.theta.row(keep[i]);
      trial_of.push_back(static_cast<std::int64_t>(t));
      cls.push_back(trials[t].cls);
    }
  }
  const int n = static_cast<int>(theta.rows());
  for (Metric metric : {Metric::Angle, Metric::GeodesicApprox}) {
    PairwiseOptions po;
    po.metric = metric;
    const Eigen::MatrixXd M = pairwise_distances(cmu16(), theta, po);
    KnnOptions o;
    o.metric = metric;
    o.k = 1;
    o.groups = trial_of;
    const KnnResult r = knn_graph(cmu16(), theta, o);
    int correct_matrix = 0, correct_knn = 0;
    for (std::size_t t = 0; t < trials.size(); ++t) {
      std::vector<int> queries, refs;
      for (int i = 0; i < n; ++i) (trial_of[i] == static_cast<std::int64_t>(t) ? queries : refs).push_back(i);
      const std::vector<int> nn = nearest_neighbours(M, queries, refs);
      for (std::size_t a = 0; a < queries.size(); ++a) {
        EXPECT_EQ(r.indices(queries[a], 0), nn[a]) << metric_name(metric) << " frame " << queries[a];
        EXPECT_EQ(r.distances(queries[a], 0), M(queries[a], nn[a]));
        correct_matrix += cls[nn[a]] == trials[t].cls;
        correct_knn += cls[r.indices(queries[a], 0)] == trials[t].cls;
      }
    }
    EXPECT_EQ(correct_knn, correct_matrix) << metric_name(metric);
  }
}

}  // namespace
}  // namespace posegeo
