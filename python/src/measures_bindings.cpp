// Measures, the geodesic, distance matrices.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <exception>
#include <mutex>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/measures/pairwise.hpp"

namespace posegeo::python {

namespace {

void check_segments(int segments) {
  // The library checks too; the same words, before any work is done.
  if (segments < 1 || segments > 1000000)
    value_error("segments must be between 1 and 1000000, not " + std::to_string(segments));
}

std::vector<std::string> metric_names() {
  std::vector<std::string> names;
  for (Metric m : all_metrics()) names.emplace_back(metric_name(m));
  return names;
}

// The `geodesic` object of the CLI's JSON (cli.md), plus line_energy and message.
py::dict report(const GeodesicSummary& g, int segments) {
  py::dict d;
  d["length"] = g.length;
  d["line_length"] = g.line_length;
  d["ratio"] = g.ratio;
  d["energy"] = g.energy;
  d["line_energy"] = g.line_energy;
  d["iterations"] = g.iterations;
  d["successful_steps"] = g.successful_steps;
  d["converged"] = g.converged;
  d["status"] = std::string(geodesic_status_name(g.status));
  d["message"] = g.message;
  d["seconds"] = g.seconds;
  d["regularization_weight"] = g.regularization_weight;
  d["segments"] = segments;
  d["curve"] = "geodesic";
  return d;
}

py::object distance_of(const Skeleton& s, const CArray& a, const CArray& b, const std::string& metric, int segments,
                       bool limits, double regularization, double max_seconds, bool with_report) {
  const MeasureSpec spec = measure_spec_of(parse_metric(metric), segments, limits, regularization, max_seconds);
  auto x = as_pose(a, s, "a");
  auto y = as_pose(b, s, "b");
  DistanceReport r;
  {
    py::gil_scoped_release release;
    r = distance_report(s, x, y, spec);
  }
  if (!with_report) return py::float_(r.value);
  py::dict d;
  if (r.geodesic) d = report(*r.geodesic, segments);
  return py::make_tuple(r.value, d);
}

py::dict distances_of(const Skeleton& s, const CArray& a, const CArray& b, const std::string& metrics,
                      int segments, bool limits, double regularization, double max_seconds) {
  std::vector<Metric> list = parse_metric_list(metrics);
  std::vector<MeasureSpec> specs;
  for (Metric m : list) specs.push_back(measure_spec_of(m, segments, limits, regularization, max_seconds));
  auto x = as_pose(a, s, "a");
  auto y = as_pose(b, s, "b");
  std::vector<double> values(list.size());
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < list.size(); ++i) values[i] = distance_report(s, x, y, specs[i]).value;
  }
  py::dict d;
  for (std::size_t i = 0; i < list.size(); ++i) d[py::str(std::string(metric_name(list[i])))] = values[i];
  return d;
}

py::tuple geodesic_of(const Skeleton& s, const CArray& a, const CArray& b, int segments, bool limits, bool line,
                      int max_iterations, const std::string& solver, double max_seconds, double regularization) {
  check_segments(segments);
  auto x = as_pose(a, s, "a");
  auto y = as_pose(b, s, "b");
  GeodesicOptions o;
  o.segments = segments;
  o.limits = limits;
  o.max_iterations = max_iterations;
  o.solver = parse_geodesic_solver(solver);
  o.max_seconds = max_seconds;
  o.regularization = regularization;
  std::string why;
  if (!o.IsValid(&why)) value_error(why);
  Geodesic g;
  {
    py::gil_scoped_release release;
    g = geodesic(s, x, y, o);
    if (line) g.curve = straight_line(x, y, segments);
  }
  py::dict r = report(g.summary, segments);
  if (line) r["curve"] = "line";
  return py::make_tuple(copy_rows(g.curve), r);
}

// Options of the matrix functions, stopped by Ctrl-C or the progress callback
// (interruptible.hpp).
struct MatrixCall {
  PairwiseOptions options;
  Interruptible stop;

  MatrixCall(const MeasureSpec& spec, int threads, std::optional<py::function> progress)
      : stop(std::move(progress)) {
    static_cast<MeasureSpec&>(options) = spec;
    if (threads < 0) value_error("threads must be 0 (all cores) or positive (got " + std::to_string(threads) + ")");
    options.threads = threads;
    options.progress = stop.hook();
  }
  // Runs the library's matrix function without the GIL; raises what stopped it.
  template <class F>
  Eigen::MatrixXd run(F&& compute) {
    return stop.run([&]() -> Eigen::MatrixXd { return compute(); });
  }
};

py::array pairwise_of(const Skeleton& s, const CArray& thetas, const std::string& metric, int segments,
                      bool limits, double regularization, double max_seconds, int threads,
                      std::optional<py::function> progress) {
  MatrixCall call(measure_spec_of(parse_metric(metric), segments, limits, regularization, max_seconds), threads,
                  std::move(progress));
  auto T = as_poses(thetas, s, "thetas");
  return symmetric_to_numpy(call.run([&] { return pairwise_distances(s, T, call.options); }));
}

py::array cross_of(const Skeleton& s, const CArray& a, const CArray& b, const std::string& metric, int segments,
                   bool limits, double regularization, double max_seconds, int threads,
                   std::optional<py::function> progress) {
  MatrixCall call(measure_spec_of(parse_metric(metric), segments, limits, regularization, max_seconds), threads,
                  std::move(progress));
  auto A = as_poses(a, s, "a");
  auto B = as_poses(b, s, "b");
  return owned_array(call.run([&] { return cross_distances(s, A, B, call.options); }));
}

}  // namespace

MeasureSpec measure_spec_of(Metric metric, int segments, bool limits, double regularization, double max_seconds) {
  MeasureSpec spec;
  spec.metric = metric;
  spec.segments = segments;
  spec.limits = limits;
  spec.geodesic.regularization = regularization;
  spec.geodesic.max_seconds = max_seconds;
  check_segments(segments);
  check_measure_spec(spec);
  return spec;
}

void init_measures(py::module_& m) {
  m.attr("metrics") = metric_names();

  m.def("distance", &distance_of, py::arg("skeleton"), py::arg("a"), py::arg("b"),
        py::arg("metric") = "geodesic-approx", py::arg("segments") = 10, py::arg("limits") = false,
        py::arg("regularization") = GeodesicOptions{}.regularization, py::arg("max_seconds") = 0.0,
        py::arg("report") = false,
        R"doc(distance(skeleton, a, b, metric='geodesic-approx', segments=10, limits=False, regularization=1e-07, max_seconds=0.0, report=False) -> float | (float, dict)

The distance between poses `a` and `b` (each (dofs,), radians) by one measure
of :data:`metrics`:

- ``angle``: ‖θ₁ − θ₂‖ (radians)
- ``position``: ‖F(θ₁) − F(θ₂)‖
- ``spheres``: sqrt(Σ_b (l_b·∠(u_b¹, u_b²))²)
- ``geodesic-approx``: length of F along the straight line in angle space, `segments` pieces
- ``geodesic``: length of the discrete geodesic of `segments` pieces (`limits`: inside the
  ASF joint limits)

All but ``angle`` are in the ASF length unit, on the pose-only F. The pair is
taken in the direction a matrix takes it, so the value is its entry bit for bit.
`regularization` and `max_seconds` are the exact geodesic's (see :func:`geodesic`).
`report=True` returns (distance, report): for ``geodesic`` the solve's dict as
:func:`geodesic` gives it (length, ratio, status, ...), else an empty dict.)doc");

  m.def("distances", &distances_of, py::arg("skeleton"), py::arg("a"), py::arg("b"), py::arg("metrics") = "all",
        py::arg("segments") = 10, py::arg("limits") = false,
        py::arg("regularization") = GeodesicOptions{}.regularization, py::arg("max_seconds") = 0.0,
        R"doc(distances(skeleton, a, b, metrics='all', segments=10, limits=False, regularization=1e-07, max_seconds=0.0) -> dict

Several measures at once: `metrics` is 'all' or a comma list of names; returns
{name: distance}, like the ``distances`` object of ``posegeo distance --json``.)doc");

  m.def("geodesic", &geodesic_of, py::arg("skeleton"), py::arg("a"), py::arg("b"), py::arg("segments") = 10,
        py::arg("limits") = false, py::arg("line") = false, py::arg("max_iterations") = GeodesicOptions{}.max_iterations,
        py::arg("solver") = std::string(geodesic_solver_name(GeodesicOptions{}.solver)), py::arg("max_seconds") = 0.0,
        py::arg("regularization") = GeodesicOptions{}.regularization,
        R"doc(geodesic(skeleton, a, b, segments=10, limits=False, line=False, max_iterations=500, solver='block-tridiagonal', max_seconds=0.0, regularization=1e-07) -> (curve, report)

The discrete geodesic θ₀…θ_N between poses `a` and `b` (N = `segments`): the
curve with fixed ends minimising Σ‖F(θₙ₋₁) − F(θₙ)‖², started from the straight
line (trust region, see `solver`; computed without the GIL).

Returns `curve`, an (N+1) × dofs array (row 0 is `a`, row N is `b`), and a dict
with the keys of the CLI's ``geodesic`` object: length, line_length, ratio,
energy, iterations, converged, seconds, status (plus line_energy,
successful_steps, message, segments, curve, regularization_weight). `limits` keeps the interior points inside the ASF joint limits
(widened to the end poses). `line=True` returns the straight line as the curve
(what ``posegeo geodesic --line`` writes); the report is still the geodesic's.
`solver`: 'block-tridiagonal' (posegeo's own Levenberg–Marquardt, the default
and the CLI's), 'ceres' (the reference) or 'gradient-descent' (projected
gradient descent with Armijo backtracking: with `max_iterations` = k, what k
first-order steps reach). `max_seconds` > 0 stops the solve after that long
(status 'time_limit'); with 0 (no limit) a skeleton whose solve could run for
minutes (docs/limits.md, "Time") is refused. `regularization` ε ≥ 0 adds
ε·s·Σₙ‖θₙ − θₙ₋₁‖² to the energy (s = the line's E / Σₙ‖Δθₙ‖²), which keeps dofs
that barely move F (thumbs, toes) near the straight line; length, energy and
ratio stay those of F alone, and the report's 'regularization_weight' is ε·s.
0 = the bare energy.)doc");

  m.def(
      "straight_line",
      [](const CArray& a, const CArray& b, int segments) {
        check_segments(segments);
        auto x = as_vector(a, "a");
        auto y = as_vector(b, "b", x.size());
        return copy_rows(straight_line(x, y, segments));
      },
      py::arg("a"), py::arg("b"), py::arg("segments") = 10,
      "straight_line(a, b, segments=10) -> ndarray\n\nθₙ = a + (n/N)(b − a), n = 0…N: (N+1) × dofs.");
  m.def(
      "curve_length",
      [](const Skeleton& s, const CArray& curve) {
        auto C = as_poses(curve, s, "curve");
        py::gil_scoped_release release;
        return curve_length(s, C);
      },
      py::arg("skeleton"), py::arg("curve"),
      "curve_length(skeleton, curve) -> float\n\nΣ‖F(θₙ₋₁) − F(θₙ)‖ along a discrete curve (rows are poses).");
  m.def(
      "curve_energy",
      [](const Skeleton& s, const CArray& curve) {
        auto C = as_poses(curve, s, "curve");
        py::gil_scoped_release release;
        return curve_energy(s, C);
      },
      py::arg("skeleton"), py::arg("curve"),
      "curve_energy(skeleton, curve) -> float\n\nΣ‖F(θₙ₋₁) − F(θₙ)‖² along a discrete curve (rows are poses).");

  m.def("pairwise", &pairwise_of, py::arg("skeleton"), py::arg("thetas"), py::arg("metric") = "geodesic-approx",
        py::arg("segments") = 10, py::arg("limits") = false,
        py::arg("regularization") = GeodesicOptions{}.regularization, py::arg("max_seconds") = 0.0,
        py::arg("threads") = 0, py::arg("progress") = py::none(),
        R"doc(pairwise(skeleton, thetas, metric='geodesic-approx', segments=10, limits=False, regularization=1e-07, max_seconds=0.0, threads=0, progress=None) -> ndarray

The symmetric n × n matrix (zero diagonal, C order) of `metric` between the rows
of `thetas` (n × dofs): the same numbers as ``posegeo matrix``, bit for bit, for
any thread count. `threads` = 0 uses all cores; the GIL is released.
`progress(done, total)`, if given, is called now and then; an exception it raises, or
Ctrl-C, stops the computation at the next tile (at most every 0.1 s), not at its end.)doc");

  m.def("cross", &cross_of, py::arg("skeleton"), py::arg("a"), py::arg("b"), py::arg("metric") = "geodesic-approx",
        py::arg("segments") = 10, py::arg("limits") = false,
        py::arg("regularization") = GeodesicOptions{}.regularization, py::arg("max_seconds") = 0.0,
        py::arg("threads") = 0, py::arg("progress") = py::none(),
        R"doc(cross(skeleton, a, b, metric='geodesic-approx', segments=10, limits=False, regularization=1e-07, max_seconds=0.0, threads=0, progress=None) -> ndarray

The na × nb matrix of `metric` between the rows of `a` (na × dofs) and of `b`
(nb × dofs). Options as for :func:`pairwise`.)doc");
}

}  // namespace posegeo::python
