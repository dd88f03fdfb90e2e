// Pieces of the mean-pose experiment: the closed-form gradient of geodesic-approx
// against central differences, the value against the measure itself, the
// intrinsic mean against its defining property, bone-length errors in closed form.
#include "experiments/mean_pose.hpp"

#include <gtest/gtest.h>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/measures/measures.hpp"

namespace posegeo::experiments {
namespace {

struct Data {
  Skeleton s;
  Motion m;
};

const Data& data() {
  static const Data d = [] {
    const std::string dir = find_data_dir();
    Data x{read_asf(dir + "/subjects/14/14.asf"), {}};
    x.m = read_amc(dir + "/subjects/14/14_06.amc.gz", x.s);
    return x;
  }();
  return d;
}

TEST(MeanPose, GradientMatchesCentralDifferences) {
  const Data& d = data();
  const Eigen::VectorXd a = d.m.theta.row(10).transpose(), b = d.m.theta.row(70).transpose();
  Eigen::VectorXd g;
  const double v = geodesic_approx_with_gradient(d.s, a, b, 10, &g);
  EXPECT_NEAR(v, geodesic_approx_distance(d.s, a, b, 10), 1e-10 * v);
  const double h = 1e-6;
  double worst = 0;
  for (int k = 0; k < d.s.dofs; ++k) {
    Eigen::VectorXd ap = a, am = a;
    ap[k] += h;
    am[k] -= h;
    const double fd = (geodesic_approx_distance(d.s, ap, b, 10) - geodesic_approx_distance(d.s, am, b, 10)) / (2 * h);
    worst = std::max(worst, std::abs(fd - g[k]));
  }
  EXPECT_LT(worst, 1e-5 * std::max(1.0, g.norm()));
  EXPECT_GT(g.norm(), 0);
}

TEST(MeanPose, IntrinsicMeanIsStationary) {
  const Data& d = data();
  RowMatrixXd thetas(12, d.s.dofs);
  for (int i = 0; i < 12; ++i) thetas.row(i) = d.m.theta.row(40 * i);
  const IntrinsicMean im = intrinsic_mean(d.s, thetas, 10, 500, 2);
  EXPECT_TRUE(im.converged) << im.message;
  // f recomputed independently from the measure.
  double f = 0;
  for (int i = 0; i < 12; ++i) f += std::pow(geodesic_approx_distance(d.s, im.theta, thetas.row(i).transpose(), 10), 2);
  EXPECT_NEAR(f, im.objective, 1e-9 * f);
  // Near a minimum: moving along any coordinate does not lower f by more than rounding.
  for (int k = 0; k < d.s.dofs; k += 5) {
    for (double step : {1e-3, -1e-3}) {
      Eigen::VectorXd t = im.theta;
      t[k] += step;
      double ft = 0;
      for (int i = 0; i < 12; ++i) ft += std::pow(geodesic_approx_distance(d.s, t, thetas.row(i).transpose(), 10), 2);
      EXPECT_GT(ft, f - 1e-6 * f) << "dof " << k;
    }
  }
  // The same bits with one thread.
  const IntrinsicMean one = intrinsic_mean(d.s, thetas, 10, 500, 1);
  EXPECT_EQ(one.theta, im.theta);
}

TEST(MeanPose, BoneLengthErrorsOfAScaledPoseAndOfAMean) {
  const Data& d = data();
  const Eigen::VectorXd F0 = forward_kinematics(d.s, d.m.theta.row(0).transpose());
  // Every joint position scaled by 1.1 about the root (F is root-relative): every
  // bone is 10 % too long, in closed form.
  const auto scaled = bone_length_errors(d.s, 1.1 * F0);
  ASSERT_FALSE(scaled.empty());
  for (double e : scaled) EXPECT_NEAR(e, 0.1, 1e-9);
  // Arms up and arms down: the midpoint of the two joint-position vectors shortens bones.
  Eigen::VectorXd mid = F0;
  for (int i = 1; i < 60; ++i) mid += forward_kinematics(d.s, d.m.theta.row(i * 8).transpose());
  mid /= 60;
  const auto e = bone_length_errors(d.s, mid);
  EXPECT_GT(*std::max_element(e.begin(), e.end()), 0.05);
}

}  // namespace
}  // namespace posegeo::experiments
