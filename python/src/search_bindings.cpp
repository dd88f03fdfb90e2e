// posegeo.knn: exact k nearest neighbours (knn.hpp). The sparse k-NN graph for
// scikit-learn is built from its arrays in posegeo/__init__.py (knn_graph).
#include <pybind11/stl.h>

#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "posegeo/search/knn.hpp"

namespace posegeo::python {

namespace {

using IntArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

std::vector<std::int64_t> ints(const std::optional<IntArray>& a, const char* what) {
  if (!a) return {};
  if (a->ndim() != 1) value_error(std::string(what) + " must be 1-D, not " + shape_text(*a));
  return std::vector<std::int64_t>(a->data(), a->data() + a->shape(0));
}

py::tuple knn_of(const Skeleton& s, const CArray& database, const std::optional<CArray>& queries, int k,
                 const std::string& metric, int segments, bool limits, double regularization, double max_seconds,
                 const std::optional<IntArray>& groups,
                 const std::optional<IntArray>& frames, const std::optional<IntArray>& query_groups,
                 const std::optional<IntArray>& query_frames, long window, int threads,
                 std::optional<py::function> progress, bool stats) {
  KnnOptions o;
  static_cast<MeasureSpec&>(o) = measure_spec_of(parse_metric(metric), segments, limits, regularization, max_seconds);
  o.k = k;
  if (threads < 0) value_error("threads must be 0 (all cores) or positive (got " + std::to_string(threads) + ")");
  o.threads = threads;
  o.groups = ints(groups, "groups");
  o.frames = ints(frames, "frames");
  o.query_groups = ints(query_groups, "query_groups");
  o.query_frames = ints(query_frames, "query_frames");
  o.window = window;
  if (o.window >= 0 && o.groups.empty()) value_error("window needs groups (and frames)");
  Interruptible stop(std::move(progress));
  o.progress = stop.hook();
  auto db = as_poses(database, s, "database");
  KnnResult r;
  if (queries) {
    auto q = as_poses(*queries, s, "queries");
    r = stop.run([&] { return knn_search(s, db, q, o); });
  } else {
    r = stop.run([&] { return knn_graph(s, db, o); });
  }
  py::array_t<std::int64_t> idx({r.indices.rows(), r.indices.cols()});
  std::copy(r.indices.data(), r.indices.data() + r.indices.size(), idx.mutable_data());
  py::array dist = copy_rows(r.distances);
  if (!stats) return py::make_tuple(idx, dist);
  py::dict st;
  st["pairs_evaluated"] = r.pairs_evaluated;
  st["pairs_total"] = r.pairs_total;
  return py::make_tuple(idx, dist, st);
}

}  // namespace

void init_search(py::module_& m) {
  m.def("knn", &knn_of, py::arg("skeleton"), py::arg("database"), py::arg("queries") = py::none(),
        py::arg("k") = 10, py::arg("metric") = "geodesic-approx", py::arg("segments") = 10,
        py::arg("limits") = false, py::arg("regularization") = GeodesicOptions{}.regularization,
        py::arg("max_seconds") = 0.0, py::arg("groups") = py::none(), py::arg("frames") = py::none(),
        py::arg("query_groups") = py::none(), py::arg("query_frames") = py::none(), py::arg("window") = -1,
        py::arg("threads") = 0, py::arg("progress") = py::none(), py::arg("stats") = false,
        R"doc(knn(skeleton, database, queries=None, k=10, metric='geodesic-approx', segments=10, limits=False, regularization=1e-07, max_seconds=0.0, groups=None, frames=None, query_groups=None, query_frames=None, window=-1, threads=0, progress=None, stats=False) -> (indices, distances[, stats])

Exact k nearest neighbours among the rows of `database` (n × dofs) of every row
of `queries`, or, without queries, of every database row (a k-NN graph; a row
is never its own neighbour). Returns int64 `indices` and float64 `distances`,
both (queries, k), ascending per row, ties by the smaller index; the distances
are those of :func:`pairwise` / :func:`cross` bit for bit. The measure is only
evaluated where its Euclidean lower bound does not rule a row out.

Exclusions (leave-one-out): database row j is never a neighbour of query q when
groups[j] == query_groups[q] and, with window >= 0, |frames[j] - query_frames[q]|
<= window. For a graph, query_groups/query_frames default to groups/frames.
The measure's keyword arguments (metric, segments, limits, regularization,
max_seconds) are those of :func:`pairwise`, with the same defaults.
`stats=True` adds {'pairs_evaluated', 'pairs_total'}. The GIL is released.
`progress(done, total)`, if given, is called now and then; an exception it raises, or
Ctrl-C (with or without a callback), stops the search at the next block of queries
(at most every 0.1 s), not at its end.)doc");
}

}  // namespace posegeo::python
