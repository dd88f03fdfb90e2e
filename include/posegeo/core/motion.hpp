#pragma once
// A motion: joint angles of every frame in radians, plus the root channels.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "posegeo/core/skeleton.hpp"

namespace posegeo {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXi64 = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Motion {
  std::string source;   // file it was read from
  double fps = 120.0;   // AMC files carry none: 120 Hz (CMU) unless told otherwise
  RowMatrixXd theta;    // frames × skeleton.dofs, radians (θ layout of skeleton.hpp)
  // frames × 6: TX TY TZ (length unit) RX RY RZ (radians), always in this order
  // whatever the file's root order; composed with the skeleton's root order.
  RowMatrixXd root;
  std::vector<long> frame_numbers;  // as in the file (AMC: 1, 2, ...)

  int frames() const { return static_cast<int>(theta.rows()); }
  int dofs() const { return static_cast<int>(theta.cols()); }
};

// Reads a motion's angles by bone name onto another skeleton of the same topology
// (the cross-subject rule of conventions.md). Throws InputError on a mismatch.
Motion retarget(const Motion& motion, const Skeleton& from, const Skeleton& to);

}  // namespace posegeo
