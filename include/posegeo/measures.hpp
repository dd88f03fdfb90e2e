#pragma once
// The pose measures of the paper (conventions.md, "Measures"). All but `angle`
// are on pose-only F(θ), in the ASF length unit.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "posegeo/geodesic.hpp"
#include "posegeo/skeleton.hpp"

namespace posegeo {

enum class Metric { Angle, Position, Spheres, GeodesicApprox, Geodesic };

// All five, in the order of conventions.md.
const std::vector<Metric>& all_metrics();
// "angle", "position", "spheres", "geodesic-approx", "geodesic".
std::string_view metric_name(Metric m);
// Throws UsageError("unknown metric 'x' (expected angle, position, ...)").
Metric parse_metric(std::string_view name);
// "all" or a comma list of names (no duplicates kept, order as given).
std::vector<Metric> parse_metric_list(std::string_view list);

using PoseRef_ = const Eigen::Ref<const Eigen::VectorXd>&;

// ‖θ₁ − θ₂‖₂ (radians).
double angle_distance(PoseRef_ a, PoseRef_ b);
// ‖F(θ₁) − F(θ₂)‖₂.
double position_distance(const Skeleton& s, PoseRef_ a, PoseRef_ b);
// sqrt(Σ_b (l_b·∠(u_b¹, u_b²))²) over bones with l_b > 0, ∠ = atan2(‖u×v‖, u·v).
double spheres_distance(const Skeleton& s, PoseRef_ a, PoseRef_ b);
// Σₙ ‖F(θₙ₋₁) − F(θₙ)‖ along the straight line in angle space, N = segments ≥ 1.
double geodesic_approx_distance(const Skeleton& s, PoseRef_ a, PoseRef_ b, int segments = 10);
// The same with Fa = F(a), Fb = F(b) already known: N − 1 forward kinematics
// instead of N + 1 (distance matrices reuse each frame's F). Same bits as above.
double geodesic_approx_distance(const Skeleton& s, PoseRef_ a, PoseRef_ b, PoseRef_ Fa, PoseRef_ Fb,
                                int segments);

struct MeasureOptions {
  int segments = 10;    // geodesic-approx and geodesic
  bool limits = false;  // geodesic: stay inside the joint-limit box
  // The solver settings of Metric::Geodesic; its segments and limits are the two above.
  GeodesicOptions geodesic;
};

// The direction in which posegeo evaluates a pair: from the lexicographically
// smaller θ to the larger. distance() and every matrix (pairwise.hpp) apply it,
// so d(a, b) = d(b, a) exactly and a single distance() call gives the matrix
// entry of the exact geodesic bit for bit. True when a pair is taken from `a`.
bool evaluated_from_first(PoseRef_ a, PoseRef_ b);

// Any measure by name, the pair taken in the direction of evaluated_from_first;
// Metric::Geodesic solves the geodesic (geodesic.hpp) and returns its length.
double distance(const Skeleton& s, Metric m, PoseRef_ a, PoseRef_ b, const MeasureOptions& options = {});
// The GeodesicOptions of a measure call (segments and limits put in).
GeodesicOptions geodesic_options(const MeasureOptions& options);

}  // namespace posegeo
