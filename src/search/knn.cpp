// Exact k-NN search (knn.hpp): a Euclidean lower bound on features, then the
// measure itself on the candidates in increasing bound order, stopping when the
// next bound exceeds the k-th best distance.
//
// Per query (run_dense):
//   1. a projected bound of every row (the first principal axes of the features,
//      in float: one GEMM per block of queries); of the 4k rows nearest by it,
//      the k with the smallest full bounds get the measure, which gives R = the
//      k-th best distance so far;
//   2. every non-excluded row whose projected bound does not exclude R gets its
//      full bound; those with bound ≤ R are evaluated in increasing bound order,
//      in small chunks, R shrinking as better rows are found, until the next
//      bound exceeds R.
// Rows never evaluated have a bound > R ≥ their distance's lower bound, so the
// result is exact. Bounds come from a different computation than the measure
// (forward_kinematics_batch instead of the kernels' own F), so "exceeds" means by
// more than a relative 1e-8 plus 1e-10: far above their rounding (~1e-15
// relative) and far below any gap that would matter.
//
// The same stage serves one query and a whole graph: a kd-tree (nanoflann) was
// 2-6× slower per single query on 88,166 CMU frames even for easy queries, since
// in 84 dimensions its cells are split along few of them (bench/README.md).
//
// Distances are computed by PairDistances (the matrix kernels on chosen pairs):
// a pair's value depends only on its two poses (pairwise.hpp), so these are the
// bits of pairwise_distances. Queries are independent tasks taken from a shared
// counter, each computed by one thread alone, so the result is the same bits for
// any thread count.
#include "posegeo/search/knn.hpp"
#include "posegeo/measures/metric_table.hpp"

#include <omp.h>

#include <map>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <Eigen/Eigenvalues>
#include <string>
#include <utility>
#include <vector>

#include "posegeo/core/error.hpp"
#include "measures/measure_checks.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/measures/pairwise.hpp"
#include "posegeo/core/threads.hpp"

namespace posegeo {
namespace {

using Index = std::uint32_t;

constexpr double kRelSlack = 1e-8, kAbsSlack = 1e-10;
constexpr double kFloatMargin = 2e-5;  // the float stage's error allowance (run_dense)

// The largest squared bound a row may have and still need its distance evaluated.
double threshold_sq(double r) {
  const double t = r * (1 + kRelSlack) + kAbsSlack;
  return t * t;
}

// φ(θ) of knn.hpp, all columns.
RowMatrixXd bound_features(const Skeleton& s, Metric m, const Eigen::Ref<const RowMatrixXd>& thetas) {
  switch (metric_definition(m).bound) {  // the measure's row of the table (metric_table.hpp)
    case BoundFeatures::Theta: return thetas;
    case BoundFeatures::Positions: {
      RowMatrixXd F(thetas.rows(), 3 * s.points());
      forward_kinematics_batch(s, thetas, F);
      return F;
    }
    case BoundFeatures::BoneVectors: {
      const int nb = s.num_bones();
      RowMatrixXd U = RowMatrixXd::Zero(thetas.rows(), 3 * nb);
      Eigen::Matrix3Xd u(3, nb);
      for (Eigen::Index i = 0; i < thetas.rows(); ++i) {
        bone_directions(s, thetas.row(i).transpose(), u);
        for (int b = 0; b < nb; ++b) {
          const double len = s.sphere_lengths[b], norm = u.col(b).norm();
          if (len > 0 && norm > 0) U.row(i).segment<3>(3 * b) = (len / norm) * u.col(b).transpose();
        }
      }
      return U;
    }
  }
  throw UsageError("unknown metric");
}

// The columns that vary over the rows of a and b (the others add exact zeros).
std::vector<int> varying_columns(const RowMatrixXd& a, const RowMatrixXd* b) {
  std::vector<int> keep;
  for (int k = 0; k < a.cols(); ++k) {
    const double v = a.rows() > 0 ? a(0, k) : 0.0;
    bool varies = false;
    for (Eigen::Index i = 0; i < a.rows() && !varies; ++i) varies = a(i, k) != v;
    if (b)
      for (Eigen::Index i = 0; i < b->rows() && !varies; ++i) varies = (*b)(i, k) != v;
    if (varies) keep.push_back(k);
  }
  if (keep.empty()) keep.push_back(0);
  return keep;
}

RowMatrixXd select_columns(const RowMatrixXd& m, const std::vector<int>& cols) {
  RowMatrixXd out(m.rows(), cols.size());
  for (std::size_t k = 0; k < cols.size(); ++k) out.col(k) = m.col(cols[k]);
  return out;
}

// Which rows a query may not have as neighbours.
struct Exclusion {
  const KnnOptions& o;
  bool self;  // graph: the query's own row
  bool any() const { return self || !o.groups.empty(); }
  bool operator()(std::size_t q, Index j) const {
    if (self && j == q) return true;
    if (o.groups.empty() || o.groups[j] != o.query_groups[q]) return false;
    return o.window < 0 || std::llabs(o.frames[j] - o.query_frames[q]) <= o.window;
  }
};

using Cand = std::pair<double, Index>;  // (squared bound or distance, row)

// The k best (distance, row) so far, ascending, ties by the smaller row.
struct Best {
  std::size_t k;
  std::vector<Cand> v;
  void add(double d, Index j) {
    const Cand c{d, j};
    if (v.size() == k) {
      if (!(c < v.back())) return;
      v.pop_back();
    }
    v.insert(std::upper_bound(v.begin(), v.end(), c), c);
  }
  double kth() const { return v.size() == k ? v.back().first : std::numeric_limits<double>::infinity(); }
};

// Per-thread buffers.
struct Work {
  std::vector<Cand> first, cands;
  std::vector<Index> chunk_rows, done;
  std::vector<std::int64_t> rows64;
  std::vector<double> vals, g;
  RowMatrixXd chunk, qblock;
  Eigen::MatrixXd out;
  Eigen::MatrixXf G;  // n × block, Xp·Qpᵀ in float (dense stage)
  std::map<std::string, long> statuses;  // Metric::Geodesic: this thread's solves
};

struct Search {
  const Skeleton& s;
  const RowMatrixXd& db;
  Eigen::Ref<const RowMatrixXd> queries;
  const RowMatrixXd& feat;   // database features (centred, kept columns)
  const Eigen::VectorXd& pnorm;  // squared norms of their projections (dense stage)
  double max_pnorm;
  const RowMatrixXd& qfeat;  // query features (the same columns and centre)
  const RowMatrixXd& qproj;  // their projections
  const Exclusion& ex;
  const PairDistances& pairs;  // the measure, the matrix's bits
  std::size_t k;
  std::size_t chunk_size;    // candidates per evaluation after the first k

  // D(db rows, query q) into best; returns the evaluations.
  std::size_t evaluate(Work& w, std::size_t q, const Index* rows, std::size_t m, Best& best) const {
    w.rows64.assign(rows, rows + m);
    w.vals.resize(m);
    pairs.evaluate(w.rows64.data(), m, static_cast<std::int64_t>(q), w.vals.data(), &w.statuses);
    for (std::size_t i = 0; i < m; ++i) best.add(w.vals[i], rows[i]);
    return m;
  }

  void too_few(std::size_t q, std::size_t have) const {
    throw UsageError("k = " + std::to_string(k) + " but query " + std::to_string(q) + " has only " +
                     std::to_string(have) + " candidate rows (database rows less exclusions)");
  }

  // The measure on w.first (the k nearest by the bound), then on w.cands (every
  // row the bound of R = that k-th distance does not rule out, any order) in
  // increasing bound order until the next bound exceeds the k-th best distance.
  std::size_t finish(std::size_t q, Work& w, Best& best, std::int64_t* idx_out, double* dist_out) const {
    std::size_t evaluated = 0;
    // A min-heap: only the candidates actually evaluated are ordered.
    const auto later = [](const Cand& x, const Cand& y) { return y < x; };
    std::make_heap(w.cands.begin(), w.cands.end(), later);
    w.done.clear();
    for (const Cand& c : w.first) w.done.push_back(c.second);
    std::sort(w.done.begin(), w.done.end());
    while (true) {
      const double limit = threshold_sq(best.kth());
      w.chunk_rows.clear();
      while (!w.cands.empty() && w.chunk_rows.size() < chunk_size && w.cands.front().first <= limit) {
        const Index j = w.cands.front().second;
        std::pop_heap(w.cands.begin(), w.cands.end(), later);
        w.cands.pop_back();
        if (!std::binary_search(w.done.begin(), w.done.end(), j)) w.chunk_rows.push_back(j);
      }
      if (w.chunk_rows.empty()) break;
      evaluated += evaluate(w, q, w.chunk_rows.data(), w.chunk_rows.size(), best);
    }
    for (std::size_t i = 0; i < k; ++i) {
      idx_out[i] = static_cast<std::int64_t>(best.v[i].second);
      dist_out[i] = best.v[i].first;
    }
    return evaluated;
  }

  // Dense stage, on the projection of the features onto their first principal
  // axes (an orthogonal projection: ‖P(x − y)‖ ≤ ‖x − y‖, a lower bound of the
  // bound), in float: gf = query q's column of G = Xp·Qpᵀ (float GEMM), and
  // g[j] = pn[j] + ‖qp‖² − 2·gf[j] the squared projected distance of the float
  // projections. Against the double projections its error is below
  // kFloatMargin·(max pn + ‖qp‖²) (24 float products err by ≤ 24·2⁻²⁴ ≈ 1.4e-6 of
  // that, the float inputs by ~1e-7), which the candidate test allows for. A
  // candidate then gets its full bound in double by direct differences before the
  // measure is evaluated; the float values only choose and prune.
  std::size_t run_dense(std::size_t q, const float* gf, Work& w, std::int64_t* idx_out, double* dist_out) const {
    const Eigen::Index n = feat.rows();
    const double qn = qproj.row(static_cast<Eigen::Index>(q)).cast<float>().cast<double>().squaredNorm();
    w.g.resize(static_cast<std::size_t>(n));
    double* g = w.g.data();
    for (Eigen::Index j = 0; j < n; ++j) g[j] = pnorm[j] + qn - 2 * static_cast<double>(gf[j]);
    // The 4k smallest (projected bound², row), a max-heap on w.first: rows come
    // in increasing order, so a tie never displaces a heap entry.
    auto& h = w.first;
    h.clear();
    Index j = 0;
    const std::size_t k0 = std::min<std::size_t>(4 * k, static_cast<std::size_t>(n));
    for (; j < n && h.size() < k0; ++j)
      if (!ex(q, j)) h.emplace_back(g[j], j);
    if (h.size() < k) too_few(q, h.size());
    std::make_heap(h.begin(), h.end());
    double top = h.front().first;
    auto offer = [&](Index r) {
      if (!(g[r] < top) || ex(q, r)) return;
      std::pop_heap(h.begin(), h.end());
      h.back() = {g[r], r};
      std::push_heap(h.begin(), h.end());
      top = h.front().first;
    };
    // Blocks of 8 with one vectorised test each: after the first rows, few pass.
    for (; j < n && j % 8 != 0; ++j) offer(j);
    for (; j + 8 <= n; j += 8) {
      bool any = false;
      for (int i = 0; i < 8; ++i) any |= g[j + i] < top;
      if (any)
        for (int i = 0; i < 8; ++i) offer(j + static_cast<Index>(i));
    }
    for (; j < n; ++j) offer(j);
    // Of these, the k with the smallest full bounds are evaluated first.
    const double* x = qfeat.row(static_cast<Eigen::Index>(q)).data();
    const Eigen::Index m = feat.cols();
    // Eight partial sums (one vector): any order of the sum is a bound within the slack.
    auto full = [&](Index r) {
      const double* y = feat.row(r).data();
      double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      Eigen::Index c = 0;
      for (; c + 8 <= m; c += 8)
        for (int i = 0; i < 8; ++i) acc[i] += (x[c + i] - y[c + i]) * (x[c + i] - y[c + i]);
      for (int i = 0; c < m; ++c, ++i) acc[i] += (x[c] - y[c]) * (x[c] - y[c]);
      return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
    };
    for (Cand& c : h) c.first = full(c.second);
    std::sort(h.begin(), h.end());
    h.resize(k);
    Best best{k, {}};
    w.chunk_rows.clear();
    for (const Cand& c : h) w.chunk_rows.push_back(c.second);
    std::size_t evaluated = evaluate(w, q, w.chunk_rows.data(), w.chunk_rows.size(), best);
    const double limit = threshold_sq(best.kth());
    const double plimit = (limit + kFloatMargin * (max_pnorm + qn)) * (1 + 1e-9);
    w.cands.clear();
    auto check = [&](Eigen::Index r) {
      if (!(g[r] <= plimit) || ex(q, static_cast<Index>(r))) return;
      const double d2 = full(static_cast<Index>(r));
      if (d2 <= limit) w.cands.emplace_back(d2, static_cast<Index>(r));
    };
    Eigen::Index r = 0;
    for (; r + 8 <= n; r += 8) {
      bool any = false;
      for (int i = 0; i < 8; ++i) any |= g[r + i] <= plimit;
      if (any)
        for (int i = 0; i < 8; ++i) check(r + i);
    }
    for (; r < n; ++r) check(r);
    return evaluated + finish(q, w, best, idx_out, dist_out);
  }
};


void check_length(const std::vector<std::int64_t>& v, Eigen::Index n, const char* what) {
  if (static_cast<Eigen::Index>(v.size()) != n)
    throw UsageError(std::string("knn: ") + what + " has " + std::to_string(v.size()) + " entries, expected " +
                     std::to_string(n));
}

// Metrics with the same bound features share an index.
int feature_kind(Metric m) { return static_cast<int>(metric_definition(m).bound); }

}  // namespace

// Queries in blocks of kBlock: one GEMM each, then two scans of the bounds per query.
constexpr std::size_t kBlock = 64;
constexpr Eigen::Index kAxes = 24;  // principal axes of the projected bound

struct KnnIndex::Impl {
  Skeleton s;
  RowMatrixXd db;
  Metric metric;
  std::vector<int> cols;   // feature columns that vary over the database
  Eigen::RowVectorXd mean; // of those columns (features are centred: smaller rounding in the dense stage)
  RowMatrixXd feat;        // database features
  Eigen::MatrixXd axes;    // first principal axes of feat (orthonormal columns)
  RowMatrixXd proj;        // feat·axes
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> projf;  // in float, for the GEMM
  Eigen::VectorXd pnorm;   // squared norms of proj's rows
  double max_pnorm = 0;
  mutable std::mutex pairs_mutex;
  mutable std::shared_ptr<const PairDistances> pairs_base;  // (db, db) for the last options
  mutable PairwiseOptions pairs_options;

  Impl(const Skeleton& sk, const Eigen::Ref<const RowMatrixXd>& database, Metric m) : s(sk), db(database), metric(m) {
    if (db.rows() >= static_cast<Eigen::Index>(std::numeric_limits<Index>::max()))
      throw UsageError("knn: the database has too many rows");
    detail::check_poses(s, db, "database poses");
    const RowMatrixXd all = bound_features(s, metric, db);
    cols = varying_columns(all, nullptr);
    feat = select_columns(all, cols);
    mean = feat.rows() > 0 ? Eigen::RowVectorXd(feat.colwise().mean()) : Eigen::RowVectorXd::Zero(feat.cols());
    feat.rowwise() -= mean;
    // Principal axes: eigenvectors of the scatter matrix, largest first.
    const Eigen::Index keep = std::min<Eigen::Index>(feat.cols(), kAxes);
    const Eigen::MatrixXd scatter = feat.transpose() * feat;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scatter);
    axes = eig.eigenvectors().rightCols(keep).rowwise().reverse();
    proj = feat * axes;
    projf = proj.cast<float>();
    pnorm = projf.cast<double>().rowwise().squaredNorm();
    max_pnorm = pnorm.size() > 0 ? pnorm.maxCoeff() : 0.0;
  }

  // Graph: the queries are database rows first… first + count − 1 (count = npos: to the end).
  KnnResult run(const Eigen::Ref<const RowMatrixXd>& queries, bool graph, KnnOptions o, std::size_t first = 0,
                std::size_t count = std::size_t(-1)) const {
    if (feature_kind(o.metric) != feature_kind(metric))
      throw UsageError(std::string("knn: an index for ") + std::string(metric_name(metric)) + " cannot search by " +
                       std::string(metric_name(o.metric)));
    if (o.k < 1) throw UsageError("knn: k must be ≥ 1, not " + std::to_string(o.k));
    if (o.threads < 0) throw UsageError("threads must be ≥ 0 (0 = all cores), not " + std::to_string(o.threads));
    if (!graph) detail::check_poses(s, queries, "query poses");
    if (!o.groups.empty()) {
      check_length(o.groups, db.rows(), "groups");
      if (o.window >= 0) check_length(o.frames, db.rows(), "frames");
      if (graph) {
        if (o.query_groups.empty()) o.query_groups = o.groups;
        if (o.query_frames.empty()) o.query_frames = o.frames;
      }
      check_length(o.query_groups, queries.rows(), "query_groups");
      if (o.window >= 0) check_length(o.query_frames, queries.rows(), "query_frames");
    }
    PairwiseOptions po;
    static_cast<MeasureSpec&>(po) = o;  // the whole measure, as `matrix` takes it
    po.threads = 1;
    // Segments and the like: checked by the matrix code on an empty problem.
    cross_distances(s, db.topRows(0), db.topRows(0), po);

    const std::size_t n = static_cast<std::size_t>(db.rows());
    if (graph && first > n) throw UsageError("knn: graph rows from " + std::to_string(first) + " of " + std::to_string(n));
    const std::size_t q_first = graph ? first : 0,
                      nq = graph ? std::min(count, n - first) : static_cast<std::size_t>(queries.rows());
    // k against the rows before the queries × k results are allocated.
    if (nq > 0 && static_cast<std::size_t>(o.k) > n - (graph ? 1 : 0))
      throw UsageError("knn: k = " + std::to_string(o.k) + " but the database has only " +
                       std::to_string(n - (graph ? 1 : 0)) + " candidate rows");
    KnnResult r;
    r.indices.resize(static_cast<Eigen::Index>(nq), o.k);
    r.distances.resize(static_cast<Eigen::Index>(nq), o.k);
    r.pairs_total = graph ? nq * (n - (n > 0)) : nq * n;
    if (nq == 0) return r;

    // Query features: the database's varying columns (a column constant over the
    // database but not the queries is left out: the bound only gets weaker).
    RowMatrixXd qf, qp;
    if (!graph) {
      qf = select_columns(bound_features(s, metric, queries), cols);
      qf.rowwise() -= mean;
      qp = qf * axes;
    }
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> qpf =
        graph ? Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>() : qp.cast<float>();
    const Exclusion ex{o, graph};
    // The database side's tables are built once per index and options.
    std::shared_ptr<const PairDistances> base;
    {
      std::lock_guard<std::mutex> lock(pairs_mutex);
      if (!pairs_base || static_cast<const MeasureSpec&>(pairs_options) != static_cast<const MeasureSpec&>(po)) {
        pairs_base = std::make_shared<const PairDistances>(s, db, db, po);
        pairs_options = po;
      }
      base = pairs_base;
    }
    const std::optional<PairDistances> own =
        graph ? std::nullopt : std::optional<PairDistances>(std::in_place, *base, queries);
    const PairDistances& pair_distances = graph ? *base : *own;
    const Search search{s,  db, queries, feat, pnorm, max_pnorm, graph ? feat : qf, graph ? proj : qp,
                        ex, pair_distances,
                        static_cast<std::size_t>(o.k), o.metric == Metric::Geodesic ? std::size_t{1} : std::size_t{8}};
    // Tasks: blocks of kBlock queries, fixed whatever the thread count.
    const std::size_t block = kBlock, tasks = (nq + block - 1) / block;

    // Queries are tasks from a shared counter (as run_tasks in src/measures).
    using clock = std::chrono::steady_clock;
    std::atomic<std::size_t> next{0}, done{0}, evaluated{0};
    std::atomic<bool> stop{false};
    std::exception_ptr error;
    if (o.progress) o.progress(0, nq);
    const int threads = static_cast<int>(
        std::min<std::size_t>(static_cast<std::size_t>(thread_count(o.threads)), tasks));
#pragma omp parallel num_threads(threads)
    {
      try {
        Work w;
        const bool reporter = o.progress && omp_get_thread_num() == 0;
        auto last = clock::now();
        std::size_t mine = 0;
        while (!stop.load(std::memory_order_relaxed)) {
          const std::size_t t = next.fetch_add(1, std::memory_order_relaxed);
          if (t >= tasks) break;
          // q: the query's row in `queries` (graph: in the database); its result row is q − q_first.
          const std::size_t q0 = q_first + t * block, q1 = std::min(q_first + nq, q0 + block);
          auto idx = [&](std::size_t q) { return r.indices.row(static_cast<Eigen::Index>(q - q_first)).data(); };
          auto dist = [&](std::size_t q) { return r.distances.row(static_cast<Eigen::Index>(q - q_first)).data(); };
          const auto& qsrc = graph ? projf : qpf;
          w.G.resize(feat.rows(), static_cast<Eigen::Index>(q1 - q0));
          w.G.noalias() = projf * qsrc.middleRows(static_cast<Eigen::Index>(q0),
                                                 static_cast<Eigen::Index>(q1 - q0)).transpose();
          for (std::size_t q = q0; q < q1; ++q)
            mine += search.run_dense(q, w.G.col(static_cast<Eigen::Index>(q - q0)).data(), w, idx(q), dist(q));
          const std::size_t now_done = done.fetch_add(q1 - q0, std::memory_order_relaxed) + (q1 - q0);
          if (reporter) {
            const auto now = clock::now();
            if (now - last >= std::chrono::milliseconds(100)) {
              last = now;
              o.progress(now_done, nq);
            }
          }
        }
        evaluated.fetch_add(mine, std::memory_order_relaxed);
#pragma omp critical(posegeo_knn_statuses)
        for (const auto& [status, count] : w.statuses) r.geodesic_status_counts[status] += count;  // sums: any order
      } catch (...) {
#pragma omp critical(posegeo_knn_error)
        if (!error) error = std::current_exception();
        stop.store(true, std::memory_order_relaxed);
      }
    }
    if (error) std::rethrow_exception(error);
    if (o.progress) o.progress(nq, nq);
    r.pairs_evaluated = evaluated.load();
    return r;
  }
};

KnnIndex::KnnIndex(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& database, Metric metric)
    : impl_(std::make_unique<Impl>(s, database, metric)) {}
KnnIndex::~KnnIndex() = default;
KnnIndex::KnnIndex(KnnIndex&&) noexcept = default;
KnnIndex& KnnIndex::operator=(KnnIndex&&) noexcept = default;
Eigen::Index KnnIndex::rows() const { return impl_->db.rows(); }
KnnResult KnnIndex::search(const Eigen::Ref<const RowMatrixXd>& queries, const KnnOptions& options) const {
  return impl_->run(queries, false, options);
}
KnnResult KnnIndex::graph(const KnnOptions& options) const { return impl_->run(impl_->db, true, options); }
KnnResult KnnIndex::graph(const KnnOptions& options, Eigen::Index first, Eigen::Index count) const {
  if (first < 0 || count < 0) throw UsageError("knn: graph rows must be ≥ 0");
  return impl_->run(impl_->db, true, options, static_cast<std::size_t>(first), static_cast<std::size_t>(count));
}

KnnResult knn_graph(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& database, const KnnOptions& options) {
  return KnnIndex(s, database, options.metric).graph(options);
}

KnnResult knn_search(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& database,
                     const Eigen::Ref<const RowMatrixXd>& queries, const KnnOptions& options) {
  return KnnIndex(s, database, options.metric).search(queries, options);
}

}  // namespace posegeo
