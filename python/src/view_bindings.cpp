// posegeo.view(...): the browser viewer's page (issue 14) from loaded skeletons and motions.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <map>

#include "bindings.hpp"
#include "posegeo/dataset/frame_selection.hpp"
#include "posegeo/error.hpp"
#include "posegeo/io/amc.hpp"
#include "view/view.hpp"  // the viewer layer's scene data is JSON: private (src/, posegeo_internal)

namespace posegeo::python {

namespace {

std::string label_of(const py::object& labels, std::size_t i, const Motion& m) {
  if (!labels.is_none()) return py::cast<std::string>(py::list(labels)[i]);
  if (!m.source.empty()) return std::filesystem::path(m.source).filename().string();
  return "motion " + std::to_string(i);
}

std::string view_page(const std::string& scene, const std::filesystem::path& out, const Skeleton& s,
                      const py::list& motions, const py::object& labels, const py::object& a, const py::object& b,
                      int segments, bool limits, double regularization, double max_seconds,
                      const std::string& metric, int stride, const py::object& knn,
                      const py::object& queries, bool pose_only, const std::string& title) {
  if (!view::page_available()) throw UsageError(view::page_missing_message());
  if (!labels.is_none() && py::len(labels) != motions.size())
    throw UsageError("view: labels must have one entry per motion");
  if (stride < 0) throw UsageError("view: stride must be positive");
  view::Json data;
  if (scene == "motion") {
    if (motions.empty()) throw UsageError("view('motion'): give motions=[...]");
    const int step = stride > 0 ? stride : 1;
    std::vector<view::Actor> actors;
    for (std::size_t i = 0; i < motions.size(); ++i) {
      const Motion& m = py::cast<const Motion&>(motions[i]);
      if (m.dofs() != s.dofs) throw UsageError("view: motion " + std::to_string(i) + " does not fit the skeleton");
      Motion thin = m;
      FrameSelection every;
      every.stride = step;
      const std::vector<int> idx = every.apply(m.frames(), m.fps, m.source);
      thin.theta.resize(static_cast<long>(idx.size()), m.dofs());
      thin.root.resize(static_cast<long>(idx.size()), 6);
      for (std::size_t k = 0; k < idx.size(); ++k) {
        thin.theta.row(static_cast<long>(k)) = m.theta.row(idx[k]);
        thin.root.row(static_cast<long>(k)) = pose_only ? Eigen::RowVectorXd::Zero(6) : Eigen::RowVectorXd(m.root.row(idx[k]));
      }
      actors.push_back({label_of(labels, i, m), m.fps / step, view::skeleton_json(s), view::global_positions(s, thin)});
    }
    data = view::motion_scene(actors);
  } else if (scene == "between") {
    if (a.is_none() || b.is_none()) throw UsageError("view('between'): give the two poses a=θ₁, b=θ₂");
    const CArray ca = py::cast<CArray>(a), cb = py::cast<CArray>(b);
    view::BetweenOptions o;
    static_cast<MeasureSpec&>(o) = measure_spec_of(Metric::Geodesic, segments, limits, regularization, max_seconds);
    data = view::between_scene(s, as_pose(ca, s, "a"), as_pose(cb, s, "b"), "a", "b", o);
  } else if (scene == "embedding") {
    if (motions.empty()) throw UsageError("view('embedding'): give motions=[...]");
    const int step = stride > 0 ? stride : 10;
    std::vector<view::EmbeddingGroup> groups;
    for (std::size_t i = 0; i < motions.size(); ++i) {
      const Motion& m = py::cast<const Motion&>(motions[i]);
      if (m.dofs() != s.dofs) throw UsageError("view: motion " + std::to_string(i) + " does not fit the skeleton");
      view::EmbeddingGroup g;
      g.label = label_of(labels, i, m);
      FrameSelection every;
      every.stride = step;
      const std::vector<int> idx = every.apply(m.frames(), m.fps, m.source);
      g.thetas.resize(static_cast<long>(idx.size()), s.dofs);
      for (std::size_t k = 0; k < idx.size(); ++k) {
        g.thetas.row(static_cast<long>(k)) = m.theta.row(idx[k]);
        g.frames.push_back(idx[k]);
      }
      groups.push_back(std::move(g));
    }
    view::EmbeddingOptions o;
    static_cast<MeasureSpec&>(o) = measure_spec_of(parse_metric(metric), segments, limits, regularization, max_seconds);
    py::gil_scoped_release release;
    data = view::embedding_scene(s, groups, o);
  } else if (scene == "neighbours") {
    if (knn.is_none()) throw UsageError("view('neighbours'): give knn=PREFIX (posegeo knn's output)");
    const std::string prefix = py::cast<std::filesystem::path>(knn).string();
    const KnnFiles k = read_knn_files(prefix);
    // The rows' files through the one loading path onto this skeleton, any format (AMC, BVH).
    MotionLoader loader(std::make_shared<const Skeleton>(s));
    RowMatrixXd qs;
    if (!queries.is_none()) qs = as_poses(py::cast<CArray>(queries), s, "queries");
    std::vector<long> show(static_cast<std::size_t>(k.indices.rows()));
    for (long q = 0; q < k.indices.rows(); ++q) show[static_cast<std::size_t>(q)] = q;
    const std::vector<view::NeighbourQuery> list = view::neighbour_queries(k, loader, show, qs);
    data = view::neighbours_scene(s, list, metric, prefix);
  } else {
    throw UsageError("view: unknown scene '" + scene + "' (motion, between, embedding or neighbours)");
  }
  if (!title.empty()) data["title"] = title;
  view::write_page(out.string(), data);
  return out.string();
}

}  // namespace

void init_view(py::module_& m) {
  m.def("view", &view_page, py::arg("scene"), py::arg("out"), py::arg("skeleton"),
        py::arg("motions") = py::list(), py::kw_only(), py::arg("labels") = py::none(), py::arg("a") = py::none(),
        py::arg("b") = py::none(), py::arg("segments") = 10, py::arg("limits") = false,
        py::arg("regularization") = GeodesicOptions{}.regularization, py::arg("max_seconds") = 0.0,
        py::arg("metric") = "geodesic-approx", py::arg("stride") = 0, py::arg("knn") = py::none(),
        py::arg("queries") = py::none(), py::arg("pose_only") = false, py::arg("title") = "",
        R"doc(view(scene, out, skeleton, motions=[], *, labels=None, a=None, b=None, segments=10, limits=False,
     regularization=1e-07, max_seconds=0.0, metric="geodesic-approx", stride=0, knn=None, queries=None, pose_only=False, title="") -> str

Writes the browser viewer's self-contained page (as `posegeo view` does) to `out`, returns its path.
scene:
  "motion"      motions as animated skeletons, world frame (pose_only=True: root at the origin);
                every `stride`-th frame (default 1).
  "between"     the straight line in angles and the exact geodesic between poses a and b (`segments`,
                `limits`), with L(line), L(geodesic), their ratio and ‖F(a) − F(b)‖.
  "embedding"   the 2-D classical MDS of every `stride`-th frame (default 10: 12 Hz of CMU's 120) of
                the motions under `metric`, coloured by motion.
  "neighbours"  posegeo knn's files knn=PREFIX (PREFIX.indices.npy, .distances.npy, .rows.tsv); the
                rows' files (AMC, BVH; relative to the rows file's folder) are read onto `skeleton`; queries are the database rows unless
                `queries` (q × dofs) gives the query poses.
labels: one per motion (default: the motion's file name). Raises ValueError when the page was not
built (no npm at build time) or on bad arguments, FormatError on bad knn files.)doc");
}

}  // namespace posegeo::python
