// The exact geodesic on BVH models whose F has fewer points than joints (joints at an
// earlier one's place): the structured solver's row groups are F's point rows, so it
// agrees with Ceres (an independent solver on the same problem) and a solve does not
// depend on the solves before it.
#include <gtest/gtest.h>

#include <filesystem>

#include "posegeo/io/bvh.hpp"
#include "posegeo/measures/geodesic.hpp"

namespace posegeo {
namespace {

TEST(GeodesicOnCoincidentJoints, OwnSolverAgreesWithCeresAndHasNoMemory) {
  for (const char* name : {"mixamo_freebvh.bvh", "mocapbank_walk.bvh", "pymo_meredith_walk.bvh"}) {
    const BvhMotion bvh = read_bvh((std::filesystem::path(POSEGEO_TEST_DATA) / "bvh" / name).string());
    const Skeleton s = bvh_skeleton(bvh);
    ASSERT_LT(s.points(), s.joints()) << name;  // the case under test
    const Motion m = bvh_motion(bvh, s);
    const Eigen::VectorXd a = m.theta.row(0).transpose(), b = m.theta.row(3).transpose(),
                          c = m.theta.row(5).transpose();
    GeodesicOptions own, ceres;
    ceres.solver = GeodesicSolver::Ceres;
    const double first = geodesic(s, a, b, own).summary.length;
    geodesic(s, b, c, own);  // another solve in between
    EXPECT_EQ(geodesic(s, a, b, own).summary.length, first) << name;
    const double ref = geodesic(s, a, b, ceres).summary.length;
    EXPECT_NEAR(first, ref, 1e-6 * ref) << name;
  }
}

}  // namespace
}  // namespace posegeo
