#pragma once
// Private to src/measures (and the search layer above it): argument checks at the boundary of the measures and
// the straight line in angle space that geodesic-approx and geodesic share.
#include <Eigen/Core>
#include <string>

#include "posegeo/core/error.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::detail {

// The largest N accepted: (N + 1) poses are evaluated per pair. The geodesic
// holds about 80 KB per segment for a CMU skeleton (the Hessian's blocks), so
// it takes fewer.
inline constexpr int kMaxSegments = 1000000;
inline constexpr int kMaxGeodesicSegments = 10000;

inline void check_pose(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta, const char* what) {
  if (theta.size() != s.dofs)
    throw UsageError(std::string(what) + " has " + std::to_string(theta.size()) + " angles, the skeleton " +
                     std::to_string(s.dofs) + " dofs");
  if (!theta.allFinite()) throw UsageError(std::string(what) + " has a non-finite angle");
}

// Every row of `thetas` (poses × dofs) a pose of `s` with finite angles (matrices, k-NN).
inline void check_poses(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas, const char* what) {
  if (thetas.cols() != s.dofs)
    throw UsageError(std::string(what) + " have " + std::to_string(thetas.cols()) + " angles per pose, the skeleton " +
                     std::to_string(s.dofs) + " dofs");
  for (Eigen::Index i = 0; i < thetas.rows(); ++i)
    if (!thetas.row(i).allFinite())
      throw UsageError(std::string(what) + ": pose " + std::to_string(i) + " has a non-finite angle");
}

inline void check_segments(int segments) {
  if (segments < 1 || segments > kMaxSegments)
    throw UsageError("segments must be between 1 and " + std::to_string(kMaxSegments) + ", not " +
                     std::to_string(segments));
}

// θₙ = a + (n/N)(b − a); exactly a at n = 0 and exactly b at n = N.
inline void line_point(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                       int n, int N, Eigen::Ref<Eigen::VectorXd> out) {
  if (n == 0) {
    out = a;
  } else if (n == N) {
    out = b;
  } else {
    const double t = static_cast<double>(n) / static_cast<double>(N);
    out = a + t * (b - a);
  }
}

}  // namespace posegeo::detail
