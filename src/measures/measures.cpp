// angle, position, spheres, geodesic-approx and the by-name dispatcher
// (conventions.md, "Measures").
#include "posegeo/measures/measures.hpp"
#include "posegeo/measures/metric_table.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "measure_checks.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo {
namespace {

// Per-thread buffers: the single-pair measures run inside caller loops, so they
// do not allocate once a thread has seen the skeleton's size.
struct Scratch {
  Eigen::VectorXd fa, fb, theta;
  Eigen::Matrix3Xd ua, ub;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

double angle_distance(PoseRef_ a, PoseRef_ b) {
  if (a.size() != b.size())
    throw UsageError("poses have " + std::to_string(a.size()) + " and " + std::to_string(b.size()) + " angles");
  return (a - b).norm();
}

double position_distance(const Skeleton& s, PoseRef_ a, PoseRef_ b) {
  detail::check_pose(s, a, "pose a");
  detail::check_pose(s, b, "pose b");
  Scratch& w = scratch();
  w.fa.resize(3 * s.points());
  w.fb.resize(3 * s.points());
  forward_kinematics(s, a, w.fa);
  forward_kinematics(s, b, w.fb);
  return (w.fa - w.fb).norm();
}

double spheres_distance(const Skeleton& s, PoseRef_ a, PoseRef_ b) {
  detail::check_pose(s, a, "pose a");
  detail::check_pose(s, b, "pose b");
  Scratch& w = scratch();
  w.ua.resize(3, s.num_bones());
  w.ub.resize(3, s.num_bones());
  bone_directions(s, a, w.ua);
  bone_directions(s, b, w.ub);
  double sum = 0;
  for (int k = 0; k < s.num_bones(); ++k) {
    const double l = s.sphere_lengths[k];
    if (!(l > 0)) continue;  // no sphere, or one counted at another bone (skeleton.hpp)
    const Eigen::Vector3d u = w.ua.col(k), v = w.ub.col(k);
    if (u == v) continue;  // exactly 0, whatever contraction does to u × u
    // atan2 of |u×v| and u·v: accurate at 0 and π, and blind to |d_b| ≠ 1.
    const double angle = std::atan2(u.cross(v).norm(), u.dot(v));
    sum += (l * angle) * (l * angle);
  }
  return std::sqrt(sum);
}

double geodesic_approx_distance(const Skeleton& s, PoseRef_ a, PoseRef_ b, PoseRef_ Fa, PoseRef_ Fb,
                                int segments) {
  detail::check_segments(segments);
  detail::check_pose(s, a, "pose a");
  detail::check_pose(s, b, "pose b");
  const int m = 3 * s.points();
  if (Fa.size() != m || Fb.size() != m)
    throw UsageError("F has " + std::to_string(Fa.size()) + " and " + std::to_string(Fb.size()) +
                     " numbers, the skeleton " + std::to_string(m));
  Scratch& w = scratch();
  w.fa.resize(m);
  w.fb.resize(m);
  w.theta.resize(s.dofs);
  // w.fa holds F(θₙ₋₁), w.fb F(θₙ); the ends come from the caller.
  double length = 0;
  w.fa = Fa;
  for (int n = 1; n <= segments; ++n) {
    if (n == segments) {
      w.fb = Fb;
    } else {
      detail::line_point(a, b, n, segments, w.theta);
      forward_kinematics(s, w.theta, w.fb);
    }
    length += (w.fa - w.fb).norm();
    w.fa.swap(w.fb);
  }
  return length;
}

double geodesic_approx_distance(const Skeleton& s, PoseRef_ a, PoseRef_ b, int segments) {
  detail::check_segments(segments);
  detail::check_pose(s, a, "pose a");
  detail::check_pose(s, b, "pose b");
  // Own buffers for the ends: the overload above uses the scratch ones.
  thread_local Eigen::VectorXd Fa, Fb;
  Fa.resize(3 * s.points());
  Fb.resize(3 * s.points());
  forward_kinematics(s, a, Fa);
  forward_kinematics(s, b, Fb);
  return geodesic_approx_distance(s, a, b, Fa, Fb, segments);
}

bool evaluated_from_first(PoseRef_ a, PoseRef_ b) {
  const Eigen::Index n = std::min(a.size(), b.size());
  for (Eigen::Index k = 0; k < n; ++k)
    if (a[k] != b[k]) return a[k] < b[k];
  return true;
}

GeodesicOptions geodesic_options(const MeasureOptions& options) {
  GeodesicOptions g = options.geodesic;
  g.segments = options.segments;
  g.limits = options.limits;
  return g;
}

double distance(const Skeleton& s, Metric m, PoseRef_ a0, PoseRef_ b0, const MeasureOptions& options) {
  const bool forward = evaluated_from_first(a0, b0);
  const MetricDefinition& def = metric_definition(m);
  if (def.uses_segments) detail::check_segments(options.segments);
  return def.pair(s, forward ? a0 : b0, forward ? b0 : a0, options);
}

DistanceReport distance_report(const Skeleton& s, PoseRef_ a0, PoseRef_ b0, const MeasureSpec& spec) {
  DistanceReport r;
  if (spec.metric != Metric::Geodesic) {
    r.value = distance(s, spec.metric, a0, b0, spec);
    return r;
  }
  const bool forward = evaluated_from_first(a0, b0);
  Geodesic g = geodesic(s, forward ? a0 : b0, forward ? b0 : a0, geodesic_options(spec));
  r.value = g.summary.length;
  r.geodesic = std::move(g.summary);
  return r;
}

void check_measure_spec(const MeasureSpec& spec) {
  if (metric_definition(spec.metric).uses_segments) detail::check_segments(spec.segments);
  if (spec.metric == Metric::Geodesic) {
    std::string why;
    if (!geodesic_options(spec).IsValid(&why)) throw UsageError(why);
  }
}

}  // namespace posegeo
