// The geodesic of conventions.md: argument checks, the straight line, the
// trivial cases, the solver call and the guards on its result.
#include "posegeo/measures/geodesic.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <limits>

#include "geodesic_solvers.hpp"
#include "measure_checks.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/core/limits.hpp"

namespace posegeo {
namespace {

bool fail(std::string* error, const std::string& why) {
  if (error) *error = why;
  return false;
}

// Length and energy of a curve, one forward kinematics per pose.
void measure_curve(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& curve, double* length, double* energy) {
  if (curve.cols() != s.dofs)
    throw UsageError("curve has " + std::to_string(curve.cols()) + " angles per pose, the skeleton " +
                     std::to_string(s.dofs) + " dofs");
  Eigen::VectorXd prev(3 * s.points()), next(3 * s.points());
  double l = 0, e = 0;
  for (Eigen::Index n = 0; n < curve.rows(); ++n) {
    forward_kinematics(s, curve.row(n).transpose(), next);
    if (n > 0) {
      const double sq = (prev - next).squaredNorm();
      l += std::sqrt(sq);
      e += sq;
    }
    prev.swap(next);
  }
  if (length) *length = l;
  if (energy) *energy = e;
}

}  // namespace

std::string_view geodesic_status_name(GeodesicStatus status) {
  switch (status) {
    case GeodesicStatus::Converged: return "converged";
    case GeodesicStatus::MaxIterations: return "max_iterations";
    case GeodesicStatus::TimeLimit: return "time_limit";
    case GeodesicStatus::IdenticalPoses: return "identical_poses";
    case GeodesicStatus::Failed: return "failed";
  }
  return "failed";
}

std::string_view geodesic_solver_name(GeodesicSolver solver) {
  switch (solver) {
    case GeodesicSolver::Ceres: return "ceres";
    case GeodesicSolver::BlockTridiagonal: return "block-tridiagonal";
    case GeodesicSolver::GradientDescent: return "gradient-descent";
  }
  return "unknown";
}

GeodesicSolver parse_geodesic_solver(std::string_view name) {
  for (GeodesicSolver s : {GeodesicSolver::Ceres, GeodesicSolver::BlockTridiagonal, GeodesicSolver::GradientDescent})
    if (name == geodesic_solver_name(s)) return s;
  throw UsageError("unknown geodesic solver '" + std::string(name) +
                   "' (expected ceres, block-tridiagonal or gradient-descent)");
}

bool GeodesicOptions::IsValid(std::string* error) const {
  if (segments < 1 || segments > detail::kMaxGeodesicSegments)
    return fail(error, "segments must be between 1 and " + std::to_string(detail::kMaxGeodesicSegments) +
                           " for the geodesic, not " + std::to_string(segments));
  if (max_iterations < 1) return fail(error, "max_iterations must be at least 1");
  if (factor_reuse < 0) return fail(error, "factor_reuse must be >= 0");
  if (!(std::isfinite(max_seconds) && max_seconds >= 0)) return fail(error, "max_seconds must be finite and >= 0");
  const std::pair<const char*, double> tolerances[] = {{"function_tolerance", function_tolerance},
                                                       {"gradient_tolerance", gradient_tolerance},
                                                       {"parameter_tolerance", parameter_tolerance}};
  for (const auto& [name, value] : tolerances)
    if (!(std::isfinite(value) && value >= 0)) return fail(error, std::string(name) + " must be finite and >= 0");
  if (solver != GeodesicSolver::Ceres && solver != GeodesicSolver::BlockTridiagonal &&
      solver != GeodesicSolver::GradientDescent)
    return fail(error, "unknown solver");
  if (!(std::isfinite(regularization) && regularization >= 0))
    return fail(error, "regularization must be finite and >= 0");
  return true;
}

double geodesic_step_flops(const Skeleton& s, const GeodesicOptions& options) {
  const double d = s.dofs, m = 3.0 * s.points(), N = options.segments;
  return 2 * (N + 1) * m * d * d + (N - 1) * d * d * d;
}

RowMatrixXd straight_line(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                          int segments) {
  detail::check_segments(segments);
  if (a.size() != b.size())
    throw UsageError("poses have " + std::to_string(a.size()) + " and " + std::to_string(b.size()) + " angles");
  RowMatrixXd curve(segments + 1, a.size());
  Eigen::VectorXd theta(a.size());
  for (int n = 0; n <= segments; ++n) {
    detail::line_point(a, b, n, segments, theta);
    curve.row(n) = theta.transpose();
  }
  return curve;
}

double curve_length(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& curve) {
  double l = 0;
  measure_curve(s, curve, &l, nullptr);
  return l;
}

double curve_energy(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& curve) {
  double e = 0;
  measure_curve(s, curve, nullptr, &e);
  return e;
}

namespace {

// The solve of geodesic() and geodesic_from(): `start` (nullptr = the line).
Geodesic solve(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& a_in,
               const Eigen::Ref<const Eigen::VectorXd>& b_in, const GeodesicOptions& options,
               const Eigen::Ref<const RowMatrixXd>* start) {
  // Own aligned copies: Eigen's vectorised reductions may group their sums by the
  // inputs' alignment, so a Ref into some matrix row could give other last bits
  // than the same pose stored elsewhere (seen in the SSE2 build). With copies a
  // single call and a matrix entry agree bit for bit, wherever the poses live.
  const Eigen::VectorXd a = a_in, b = b_in;
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("geodesic: " + why);
  detail::check_pose(s, a, "pose a");
  detail::check_pose(s, b, "pose b");
  const int N = options.segments;
  if (start) {
    if (start->rows() != N + 1 || start->cols() != s.dofs)
      throw UsageError("geodesic: the start curve is " + std::to_string(start->rows()) + " x " +
                       std::to_string(start->cols()) + ", expected " + std::to_string(N + 1) + " x " +
                       std::to_string(s.dofs));
    if (!start->allFinite()) throw UsageError("geodesic: the start curve has a non-finite angle");
  }

  Geodesic g;
  g.curve = straight_line(a, b, N);
  GeodesicSummary& sum = g.summary;
  measure_curve(s, g.curve, &sum.line_length, &sum.line_energy);
  auto finish = [&](bool converged, GeodesicStatus status, std::string message) {
    sum.converged = converged;
    sum.status = status;
    sum.message = std::move(message);
    sum.ratio = sum.line_length > 0 ? sum.length / sum.line_length : 1.0;
    return std::move(g);
  };
  if (a == b) return finish(true, GeodesicStatus::IdenticalPoses, "the end poses are identical: the curve is constant");
  sum.length = sum.line_length;
  sum.energy = sum.line_energy;
  if (N == 1) return finish(true, GeodesicStatus::Converged, "one segment has no interior pose to move");
  if (sum.line_energy == 0)
    return finish(true, GeodesicStatus::Converged, "F is the same all along the straight line: nothing to minimise");

  // ε relative to the metric's scale along the pair, E(line) / Σₙ‖Δθ‖²(line).
  if (options.regularization > 0) {
    sum.regularization_weight = options.regularization * sum.line_energy / ((b - a).squaredNorm() / N);
    if (!std::isfinite(sum.regularization_weight)) sum.regularization_weight = 0;  // ‖b − a‖² underflowed
  }
  const RowMatrixXd line = g.curve;
  if (start) g.curve.middleRows(1, N - 1) = start->middleRows(1, N - 1);

  // The box of conventions.md, widened by the line itself so that rounding in
  // a + (n/N)(b − a) never puts the start outside it.
  Eigen::VectorXd lower, upper;
  if (options.limits) {
    lower = s.lower_limits();
    upper = s.upper_limits();
    for (int k = 0; k < s.dofs; ++k) {  // a NaN limit is no limit
      if (std::isnan(lower[k])) lower[k] = -std::numeric_limits<double>::infinity();
      if (std::isnan(upper[k])) upper[k] = std::numeric_limits<double>::infinity();
    }
    lower = lower.cwiseMin(line.colwise().minCoeff().transpose());
    upper = upper.cwiseMax(line.colwise().maxCoeff().transpose());
    for (int n = 1; n < N; ++n)  // a warm start is clipped into the box
      g.curve.row(n) = g.curve.row(n).cwiseMax(lower.transpose()).cwiseMin(upper.transpose());
  }
  // A warm start is taken only where it is no worse than the line (the solver's
  // cost: E plus the regularising term, which the line minimises).
  if (start) {
    auto cost = [&](const RowMatrixXd& c, double energy) {
      if (sum.regularization_weight == 0) return energy;
      return energy + sum.regularization_weight * (c.bottomRows(N) - c.topRows(N)).squaredNorm();
    };
    double start_energy = 0;
    measure_curve(s, g.curve, nullptr, &start_energy);
    if (!(cost(g.curve, start_energy) <= cost(line, sum.line_energy))) g.curve = line;
  }
  // The solvers' memory, bounded above (limits.hpp): the Jacobians of every pose
  // (3·joints × dofs each) and five dofs × dofs blocks per interior pose (one
  // chain holding every dof; the root splits real skeletons into smaller ones).
  const double d = s.dofs, m = 3.0 * s.points();
  check_memory(8.0 * ((N + 1) * m * d + 5.0 * (N - 1) * d * d),
               "the geodesic of " + std::to_string(N) + " segments on " + std::to_string(s.dofs) + " dofs",
               s.source);
  // Its time: without a time limit, refuse what could take longer than kMaxGeodesicWork.
  const double work = geodesic_step_flops(s, options) * options.max_iterations;
  if (options.max_seconds == 0 && work > kMaxGeodesicWork) {
    std::ostringstream msg;
    msg << "the geodesic of " << N << " segments on " << s.dofs << " dofs could take " << std::setprecision(2)
        << work << " flops (" << options.max_iterations << " steps of " << geodesic_step_flops(s, options)
        << "), more than posegeo's bound of " << kMaxGeodesicWork
        << ": set a time limit (--max-seconds S, GeodesicOptions::max_seconds) or use fewer segments";
    throw InputError(s.source, 0, msg.str());
  }
  Eigen::VectorXd F0 = forward_kinematics(s, a), FN = forward_kinematics(s, b);
  detail::GeodesicProblem problem{s,       g.curve, F0, FN, options.limits ? &lower : nullptr,
                                  options.limits ? &upper : nullptr, options,
                                  sum.regularization_weight};
  const auto t0 = std::chrono::steady_clock::now();
  detail::GeodesicReport report = options.solver == GeodesicSolver::Ceres ? detail::solve_geodesic_ceres(problem)
                                  : options.solver == GeodesicSolver::GradientDescent
                                      ? detail::solve_geodesic_gradient_descent(problem)
                                      : detail::solve_geodesic_block_tridiagonal(problem);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum.iterations = report.iterations;
  sum.successful_steps = report.successful_steps;

  // The ends are exactly a and b; the result never has more energy than the line.
  g.curve.row(0) = a.transpose();
  g.curve.row(N) = b.transpose();
  double length = 0, energy = 0;
  if (g.curve.allFinite()) measure_curve(s, g.curve, &length, &energy);
  if (!g.curve.allFinite() || !(energy <= sum.line_energy)) {
    g.curve = line;
    return finish(false, GeodesicStatus::Failed,
                  report.message + " (the solver's curve had more energy than the straight line, which is returned)");
  }
  sum.length = length;
  sum.energy = energy;
  return finish(report.converged, report.status, report.message);
}

}  // namespace

Geodesic geodesic(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& a,
                  const Eigen::Ref<const Eigen::VectorXd>& b, const GeodesicOptions& options) {
  return solve(s, a, b, options, nullptr);
}

Geodesic geodesic_from(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& a,
                       const Eigen::Ref<const Eigen::VectorXd>& b, const Eigen::Ref<const RowMatrixXd>& start,
                       const GeodesicOptions& options) {
  return solve(s, a, b, options, &start);
}

}  // namespace posegeo
