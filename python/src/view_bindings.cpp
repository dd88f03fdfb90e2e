// posegeo.view(...): the browser viewer's page (issue 14) from loaded skeletons and motions.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>

#include "bindings.hpp"
#include "posegeo/dataset/frame_selection.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/output_files.hpp"
#include "view/view.hpp"  // the viewer layer's scene data is JSON: private (src/, posegeo_internal)

namespace posegeo::python {

namespace {

std::string label_of(const py::object& labels, std::size_t i, const Motion& m) {
  if (!labels.is_none()) return py::cast<std::string>(py::list(labels)[i]);
  if (!m.source.empty()) return std::filesystem::path(m.source).filename().string();
  return "motion " + std::to_string(i);
}

// The name of motion i in messages: its file, else its place in the list.
std::string file_of(const Motion& m, std::size_t i) {
  return m.source.empty() ? "motions[" + std::to_string(i) + "]" : m.source;
}

std::string view_page(const std::string& scene, const std::filesystem::path& out, const Skeleton& s,
                      const py::list& motions, const py::object& labels, const py::object& a, const py::object& b,
                      int segments, bool limits, double regularization, double max_seconds,
                      const std::string& metric, long stride, const py::object& knn,
                      const py::object& queries, bool pose_only, const std::string& title) {
  // The CLI's output rules (OutputFiles), checked before any work: a .html path that is none of
  // the inputs (the skeleton's and motions' files, the knn files and the files they name).
  view::check_page_path("out", out.string());
  if (!labels.is_none() && py::len(labels) != motions.size())
    throw UsageError("view: labels must have one entry per motion");
  if (stride < 0) throw UsageError("view: stride must be positive");
  std::vector<std::string> inputs = {s.source};
  for (const auto& m : motions) inputs.push_back(py::cast<const Motion&>(m).source);
  std::optional<KnnFiles> nn;
  std::string prefix;
  if (scene == "neighbours" && !knn.is_none()) {
    prefix = py::cast<std::filesystem::path>(knn).string();
    for (const char* ext : {".indices.npy", ".distances.npy", ".rows.tsv"}) inputs.push_back(prefix + ext);
    nn = read_knn_files(prefix);  // rows' files come back usable from here
    for (const auto& r : nn->rows) inputs.push_back(r.file);
  }
  check_outputs({out.string()}, inputs);
  FrameSelection every;
  if (stride > 0) every.stride = stride;
  view::Json data;
  if (scene == "motion") {
    if (motions.empty()) throw UsageError("view('motion'): give motions=[...]");
    const double step = stride > 0 ? static_cast<double>(stride) : 1.0;
    std::vector<view::Actor> actors;
    double coordinates = 0;
    long frames = 0;
    for (std::size_t i = 0; i < motions.size(); ++i) {
      const Motion& m = py::cast<const Motion&>(motions[i]);
      if (m.dofs() != s.dofs) throw UsageError("view: motion " + std::to_string(i) + " does not fit the skeleton");
      const std::vector<int> idx = every.apply(m.frames(), m.fps, m.source);
      frames += static_cast<long>(idx.size());
      coordinates += static_cast<double>(idx.size()) * 3 * s.points();
      view::check_page_memory(coordinates, "the page of " + std::to_string(frames) + " frames", file_of(m, i),
                              "or keep fewer frames with stride=K");
      actors.push_back({label_of(labels, i, m), m.fps / step, view::skeleton_json(s),
                        view::motion_positions(s, m, idx, pose_only)});
    }
    data = view::motion_scene(actors);
  } else if (scene == "between") {
    if (a.is_none() || b.is_none()) throw UsageError("view('between'): give the two poses a=θ₁, b=θ₂");
    const CArray ca = py::cast<CArray>(a), cb = py::cast<CArray>(b);
    view::check_page_memory(2.0 * (segments + 1) * 3 * s.points(),
                            "the page of two curves of " + std::to_string(segments) + " segments", s.source,
                            "or use fewer segments=");
    view::BetweenOptions o;
    static_cast<MeasureSpec&>(o) = measure_spec_of(Metric::Geodesic, segments, limits, regularization, max_seconds);
    data = view::between_scene(s, as_pose(ca, s, "a"), as_pose(cb, s, "b"), "a", "b", o);
  } else if (scene == "embedding") {
    if (motions.empty()) throw UsageError("view('embedding'): give motions=[...]");
    if (stride == 0) every.stride = 10;
    std::vector<view::EmbeddingGroup> groups;
    double n = 0;
    for (std::size_t i = 0; i < motions.size(); ++i) {
      const Motion& m = py::cast<const Motion&>(motions[i]);
      if (m.dofs() != s.dofs) throw UsageError("view: motion " + std::to_string(i) + " does not fit the skeleton");
      view::EmbeddingGroup g;
      g.label = label_of(labels, i, m);
      const std::vector<int> idx = every.apply(m.frames(), m.fps, m.source);
      n += static_cast<double>(idx.size());
      view::check_embedding_memory(n, s.points(), file_of(m, i), "or keep fewer frames with a larger stride=K");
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
    if (!nn) throw UsageError("view('neighbours'): give knn=PREFIX (posegeo knn's output)");
    view::check_page_memory(static_cast<double>(nn->indices.rows()) * static_cast<double>(nn->indices.cols() + 1) * 3 *
                                s.points(),
                            "the page of " + std::to_string(nn->indices.rows()) + " queries and their neighbours",
                            prefix + ".indices.npy", "or give knn files of fewer queries");
    // The rows' files through the one loading path onto this skeleton, any format (AMC, BVH).
    MotionLoader loader(std::make_shared<const Skeleton>(s));
    RowMatrixXd qs;
    if (!queries.is_none()) qs = as_poses(py::cast<CArray>(queries), s, "queries");
    std::vector<long> show(static_cast<std::size_t>(nn->indices.rows()));
    for (long q = 0; q < nn->indices.rows(); ++q) show[static_cast<std::size_t>(q)] = q;
    const std::vector<view::NeighbourQuery> list = view::neighbour_queries(*nn, loader, show, qs);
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
        py::arg("metric") = "geodesic-approx", py::arg("stride") = 0L, py::arg("knn") = py::none(),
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
labels: one per motion (default: the motion's file name).
`out` follows posegeo's output rules (docs/limits.md, "Outputs"), checked before any work: it ends
in .html (or .htm) and is none of the inputs (the skeleton's and motions' files, the knn files and
the motions they name); it is written whole or not at all. A page whose data would pass the memory
limit (docs/limits.md, "Memory") is refused before it is built.
Raises ValueError when the page was not built (no npm at build time), on bad arguments or a bad
`out`; FormatError on bad knn files or past the memory limit.)doc");
}

}  // namespace posegeo::python
