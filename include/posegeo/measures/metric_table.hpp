#pragma once
// The measures in one table: what each is called, what it means, the one-pair
// function, which Euclidean lower bound exact search uses for it (k-NN, and the
// bounds of motion search), whether it is a function of θ's numbers. distance(),
// the matrices, k-NN, the CLI's help and Python all read it, so a new measure is
// a row here (register_metric) and, where it wants speed, a matrix kernel.
#include <functional>
#include <string>

#include "posegeo/measures/measures.hpp"

namespace posegeo {

// φ of the lower bound ‖φ(θ₁) − φ(θ₂)‖ ≤ d(θ₁, θ₂) that exact search prunes with.
enum class BoundFeatures : int {
  Theta,       // θ itself (angle)
  Positions,   // F(θ) (position; and geodesic-approx and the geodesic: any curve is at least the chord)
  BoneVectors  // l_b·u_b per bone (spheres: a chord is at most its arc)
};

struct MetricDefinition {
  std::string name;  // as --metric and Python's metric= take it
  std::string help;  // one line: what it measures
  bool angle_based = false;    // a function of θ's numbers (another parametrisation gives other values)
  bool uses_segments = false;  // takes --segments
  BoundFeatures bound = BoundFeatures::Positions;
  // The distance of one pair, taken as given (distance() has chosen the direction);
  // `spec` is the whole measure specification.
  std::function<double(const Skeleton& s, PoseRef_ a, PoseRef_ b, const MeasureSpec& spec)> pair;
};

// The row of a measure (UsageError for an id that is not in the table).
const MetricDefinition& metric_definition(Metric m);

// Adds a measure to the table and returns its id: parse_metric, all_metrics,
// the CLI's help, distance(), the matrices (each entry is `pair` on the two
// poses, multi-threaded by rows, the same bits for any thread count) and k-NN
// (exact as long as `bound` is a lower bound of it) find it. Register before
// any other thread reads the table. UsageError for a name already in it or one
// that --metric lists cannot carry (empty, ',' or "all").
Metric register_metric(MetricDefinition definition);

}  // namespace posegeo
