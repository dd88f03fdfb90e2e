#pragma once
// The pose measures of the paper (conventions.md, "Measures"). All but `angle`
// are on pose-only F(θ), in the ASF length unit.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "posegeo/measures/geodesic.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {

// The five measures of conventions.md; measures added with register_metric()
// (metric_table.hpp) take the ids after them.
enum class Metric : int { Angle, Position, Spheres, GeodesicApprox, Geodesic };

// Every measure of the table (metric_table.hpp): the five in the order of
// conventions.md, then the registered ones.
const std::vector<Metric>& all_metrics();
// "angle", "position", "spheres", "geodesic-approx", "geodesic", or a registered name.
std::string_view metric_name(Metric m);
// Throws UsageError("unknown metric 'x' (expected angle, position, ...)").
Metric parse_metric(std::string_view name);
// "all" or a comma list of names (no duplicates kept, order as given).
std::vector<Metric> parse_metric_list(std::string_view list);
// "angle, position, spheres, geodesic-approx or geodesic": the table's names, for help texts.
std::string metric_names_text();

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

// One measure with all of its options: what every request carries (a single
// distance, a matrix, a cross matrix, k-NN, a viewer scene, Python, the
// experiments), so that each option means the same everywhere. The CLI's shared
// flags (apps/posegeo/measure_args.hpp) fill it with one parser.
struct MeasureSpec {
  Metric metric = Metric::GeodesicApprox;
  int segments = 10;    // geodesic-approx and geodesic
  bool limits = false;  // geodesic: stay inside the joint-limit box
  // The solver settings of Metric::Geodesic (regularisation, time limit, solver);
  // its segments and limits are the two above.
  GeodesicOptions geodesic;
  bool operator==(const MeasureSpec&) const = default;
};
// The options of distance() (which takes its metric as an argument).
using MeasureOptions = MeasureSpec;

// Checks a specification (segments' range, the geodesic's options); UsageError saying what is wrong.
void check_measure_spec(const MeasureSpec& spec);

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

// A distance by spec.metric with what its computation reports: for
// Metric::Geodesic the solve's summary (length, status, ratio, ...), the pair
// taken in the direction of evaluated_from_first as distance() takes it.
struct DistanceReport {
  double value = 0;
  std::optional<GeodesicSummary> geodesic;
};
DistanceReport distance_report(const Skeleton& s, PoseRef_ a, PoseRef_ b, const MeasureSpec& spec);

}  // namespace posegeo
