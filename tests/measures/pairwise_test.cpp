// Distance matrices (pairwise.hpp) against the single-pair measures, numpy/scipy,
// and their own properties: exact symmetry and zero diagonal, the same bits for
// any thread count, cross_distances equal to pairwise_distances.
#include "posegeo/measures/pairwise.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cmu_data.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "measures/pairwise_blocks.hpp"  // (private: the block seam)
#include "posegeo/measures/measures.hpp"

namespace posegeo {
namespace {

const Skeleton& cmu16() {
  static const Skeleton s = read_asf(test::cmu("subjects/16/16.asf"));
  return s;
}

// Frames of a CMU trial of subject 16, every `step`-th.
RowMatrixXd cmu_frames(const std::string& trial, int step, int count) {
  const Motion m = read_amc(test::cmu("subjects/16/" + trial + ".amc.gz"), cmu16());
  RowMatrixXd out(count, m.dofs());
  for (int i = 0; i < count; ++i) out.row(i) = m.theta.row((i * step) % m.frames());
  return out;
}

// A hand-written skeleton that reaches every branch of the line kernel's plan:
// dofs in several orders, bones without dofs inside a moving chain (K = I and
// K ≠ I), a moving leaf without dofs, a zero-length bone, a root child without
// dofs followed by one with, non-trivial axes everywhere.
const char* kOddAsf = R"(:version 1.10
:name odd
:units
  mass 1
  length 1
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name hip
     direction 0.6 -0.8 0
     length 1.5
     axis 0 0 20 XYZ
  end
  begin
     id 2
     name thigh
     direction 0 -1 0
     length 4
     axis 10 -20 30 ZYX
    dof rz rx ry
    limits (-90 90) (-90 90) (-90 90)
  end
  begin
     id 3
     name knee
     direction 0.2 -0.9 0.1
     length 0.5
     axis 10 -20 30 ZYX
  end
  begin
     id 4
     name shin
     direction 0 -1 0.1
     length 3.5
     axis 45 0 -15 YZX
    dof rx
    limits (-10 170)
  end
  begin
     id 5
     name ankle
     direction 0 0 1
     length 0
     axis 0 5 0 XYZ
    dof ry rz
    limits (-45 45) (-45 45)
  end
  begin
     id 6
     name toe
     direction 0 0.3 1
     length 0.8
     axis -90 10 20 XYZ
  end
  begin
     id 7
     name spine
     direction 0 1 0
     length 2
     axis 0 0 0 XYZ
    dof ry
    limits (-30 30)
  end
  begin
     id 8
     name neck
     direction 0.1 1 0
     length 1
     axis 5 5 5 XYZ
    dof rx rz
    limits (-30 30) (-30 30)
  end
  begin
     id 9
     name head
     direction 0 1 0.2
     length 0.7
     axis 5 5 5 XYZ
    dof rz ry rx
    limits (-30 30) (-30 30) (-30 30)
  end
  begin
     id 10
     name arm
     direction 1 0 0
     length 2.5
     axis 0 0 -90 XYZ
    dof rx ry
    limits (-90 90) (-90 90)
  end
  begin
     id 11
     name hand
     direction 1 0.1 0
     length 0.6
     axis 0 0 -90 XYZ
  end
:hierarchy
  begin
    root hip spine
    hip thigh
    thigh knee
    knee shin
    shin ankle
    ankle toe
    spine neck arm
    neck head
    arm hand
  end
)";

const Skeleton& odd() {
  static const Skeleton s = parse_asf(kOddAsf, "odd.asf");
  return s;
}

RowMatrixXd random_poses(const Skeleton& s, int n, unsigned seed, double scale = 1.0) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  RowMatrixXd t(n, s.dofs);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < s.dofs; ++k) t(i, k) = u(g);
  return t;
}

double scalar(const Skeleton& s, Metric m, const RowMatrixXd& a, int i, const RowMatrixXd& b, int j, int N) {
  const Eigen::VectorXd x = a.row(i).transpose(), y = b.row(j).transpose();
  switch (m) {
    case Metric::Angle: return angle_distance(x, y);
    case Metric::Position: return position_distance(s, x, y);
    case Metric::Spheres: return spheres_distance(s, x, y);
    case Metric::GeodesicApprox: return geodesic_approx_distance(s, x, y, N);
    case Metric::Geodesic: break;
  }
  throw std::logic_error("no scalar form");
}

// The matrix is symmetric (exactly), has an exact-zero diagonal, and matches
// the single-pair measure in every entry to `rel` (relative, with an absolute
// floor of rel for entries near 0).
void expect_matches_scalar(const Skeleton& s, Metric m, const RowMatrixXd& t, int N, double rel) {
  PairwiseOptions o;
  o.metric = m;
  o.segments = N;
  const Eigen::MatrixXd D = pairwise_distances(s, t, o);
  ASSERT_EQ(D.rows(), t.rows());
  ASSERT_EQ(D.cols(), t.rows());
  EXPECT_TRUE((D.array() == D.transpose().array()).all()) << metric_name(m);
  EXPECT_TRUE((D.diagonal().array() == 0).all()) << metric_name(m);
  double worst = 0;
  for (int i = 0; i < t.rows(); ++i)
    for (int j = i + 1; j < t.rows(); ++j) {
      const double ref = scalar(s, m, t, i, t, j, N);
      const double err = std::abs(D(i, j) - ref) / std::max(1.0, ref);
      worst = std::max(worst, err);
      ASSERT_LE(err, rel) << metric_name(m) << " pair " << i << ", " << j << ": " << D(i, j) << " vs " << ref;
    }
  std::ostringstream w;
  w << worst;
  ::testing::Test::RecordProperty(std::string(metric_name(m)) + "_worst_rel", w.str());
}

// conventions.md's spheres formula, written out from the bone directions.
double spheres_reference(const Skeleton& s, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  Eigen::Matrix3Xd u(3, s.num_bones()), v(3, s.num_bones());
  bone_directions(s, x, u);
  bone_directions(s, y, v);
  double sum = 0;
  for (int b = 0; b < s.num_bones(); ++b) {
    const Eigen::Vector3d p = u.col(b), q = v.col(b);
    const double a = s.bones[b].length * std::atan2(p.cross(q).norm(), p.dot(q));
    if (s.bones[b].length > 0) sum += a * a;
  }
  return std::sqrt(sum);
}

const Metric kFast[] = {Metric::Angle, Metric::Position, Metric::Spheres, Metric::GeodesicApprox};

TEST(Pairwise, MatchesScalarMeasuresOnCmuFrames) {
  // 16_35 (run) every 3rd frame: 54 poses, past several tile and lane edges.
  const RowMatrixXd t = cmu_frames("16_35", 3, 54);
  for (Metric m : kFast) expect_matches_scalar(cmu16(), m, t, 10, 1e-12);
  PairwiseOptions o;
  o.metric = Metric::Spheres;
  const Eigen::MatrixXd S = pairwise_distances(cmu16(), t, o);
  for (int i = 0; i < t.rows(); i += 5)
    for (int j = i + 1; j < t.rows(); j += 3)
      EXPECT_NEAR(S(i, j), spheres_reference(cmu16(), t.row(i).transpose(), t.row(j).transpose()), 1e-12 * S(i, j));
}

TEST(Pairwise, MatchesScalarMeasuresOnRandomPoses) {
  // Wide random angles (±π) on both skeletons, N values on both sides of the
  // recurrence's re-anchoring (every 16 points).
  for (const Skeleton* s : {&cmu16(), &odd()}) {
    const RowMatrixXd t = random_poses(*s, 29, 7, M_PI);
    for (Metric m : kFast) expect_matches_scalar(*s, m, t, 10, 1e-12);
    expect_matches_scalar(*s, Metric::GeodesicApprox, t, 1, 1e-12);
    expect_matches_scalar(*s, Metric::GeodesicApprox, t, 3, 1e-12);
    expect_matches_scalar(*s, Metric::GeodesicApprox, t, 37, 1e-12);
  }
}

TEST(Pairwise, MatchesScalarMeasuresOnBvhModelsWithCoincidentJoints) {
  // The matrix kernels (line kernel, spheres tiles, batch F) leave out the joints that
  // are no points of their own exactly as the single-pair measures do.
  for (const char* f : {"mocapbank_walk.bvh", "mixamo_freebvh.bvh", "pymo_meredith_walk.bvh"}) {
    const BvhMotion bvh = read_bvh(std::string(POSEGEO_TEST_DATA) + "/bvh/" + f);
    const Skeleton s = bvh_skeleton(bvh);
    ASSERT_LT(s.points(), s.joints()) << f;
    const RowMatrixXd t = random_poses(s, 19, 5, M_PI);
    for (Metric m : kFast) expect_matches_scalar(s, m, t, 10, 1e-12);
    expect_matches_scalar(s, Metric::GeodesicApprox, t, 3, 1e-12);
  }
}

TEST(Pairwise, LargeAnglesUseTheSlowSinCos) {
  // |δ| beyond the fast sincos range (1e5): those lanes fall back to std::sin/cos.
  // An angle of 3e6 rad is only known to ε·3e6 ≈ 7e-10 (the scalar's θₙ as
  // much as ours), hence the looser bound.
  RowMatrixXd t = random_poses(odd(), 11, 3, 1.0);
  t(2, 0) = 3.0e6;
  t(5, 3) = -2.5e6;
  t(7, 1) = 1e6 + 0.5;
  expect_matches_scalar(odd(), Metric::GeodesicApprox, t, 10, 1e-8);
  expect_matches_scalar(odd(), Metric::Spheres, t, 10, 1e-12);
  expect_matches_scalar(odd(), Metric::Position, t, 10, 1e-12);
}

TEST(Pairwise, GeodesicApproxAtOneSegmentIsPosition) {
  // N = 1: the line has no interior point, its length is ‖F(a) − F(b)‖.
  const RowMatrixXd t = cmu_frames("16_15", 7, 20);
  PairwiseOptions o;
  o.metric = Metric::Position;
  const Eigen::MatrixXd P = pairwise_distances(cmu16(), t, o);
  o.metric = Metric::GeodesicApprox;
  o.segments = 1;
  const Eigen::MatrixXd G = pairwise_distances(cmu16(), t, o);
  EXPECT_LE((P - G).cwiseAbs().maxCoeff(), 1e-12 * P.maxCoeff());
}

TEST(Pairwise, GeodesicApproxIsAtLeastPosition) {
  // A chain of chords is never shorter than the straight chord between its ends.
  const RowMatrixXd t = random_poses(cmu16(), 30, 11, 1.0);
  PairwiseOptions o;
  o.metric = Metric::Position;
  const Eigen::MatrixXd P = pairwise_distances(cmu16(), t, o);
  o.metric = Metric::GeodesicApprox;
  const Eigen::MatrixXd G = pairwise_distances(cmu16(), t, o);
  EXPECT_TRUE((G.array() >= P.array() * (1 - 1e-14)).all());
}

TEST(Pairwise, EqualPosesGiveExactZeros) {
  RowMatrixXd t = random_poses(cmu16(), 12, 5, 1.0);
  t.row(7) = t.row(2);
  t.row(11) = t.row(2);
  for (Metric m : kFast) {
    PairwiseOptions o;
    o.metric = m;
    const Eigen::MatrixXd D = pairwise_distances(cmu16(), t, o);
    EXPECT_EQ(D(2, 7), 0.0) << metric_name(m);
    EXPECT_EQ(D(7, 11), 0.0) << metric_name(m);
    EXPECT_EQ(D(11, 2), 0.0) << metric_name(m);
    EXPECT_GT(D(2, 3), 0.0) << metric_name(m);
  }
}

TEST(Pairwise, SameBitsForAnyThreadCount) {
  // 230 poses: several tiles (96 × 96) and many columns, so threads share the work.
  const RowMatrixXd t = cmu_frames("16_15", 2, 230);
  for (Metric m : kFast) {
    PairwiseOptions o;
    o.metric = m;
    o.threads = 1;
    const Eigen::MatrixXd D1 = pairwise_distances(cmu16(), t, o);
    for (int threads : {2, 7, 0}) {
      o.threads = threads;
      const Eigen::MatrixXd D = pairwise_distances(cmu16(), t, o);
      EXPECT_TRUE((D.array() == D1.array()).all()) << metric_name(m) << " threads " << threads;
    }
  }
}

TEST(Pairwise, CrossEqualsPairwiseBitForBit) {
  // Every kernel evaluates a pair the same way whichever side it is on, so
  // cross(X, X) is pairwise(X) and a cross block is the block of the joint matrix.
  const RowMatrixXd t = cmu_frames("16_35", 4, 40);
  const RowMatrixXd a = t.topRows(13), b = t.bottomRows(27);
  for (Metric m : kFast) {
    PairwiseOptions o;
    o.metric = m;
    const Eigen::MatrixXd D = pairwise_distances(cmu16(), t, o);
    const Eigen::MatrixXd X = cross_distances(cmu16(), t, t, o);
    EXPECT_TRUE((X.array() == D.array()).all()) << metric_name(m);
    const Eigen::MatrixXd C = cross_distances(cmu16(), a, b, o);
    ASSERT_EQ(C.rows(), 13);
    ASSERT_EQ(C.cols(), 27);
    EXPECT_TRUE((C.array() == D.topRightCorner(13, 27).array()).all()) << metric_name(m);
    const Eigen::MatrixXd Ct = cross_distances(cmu16(), b, a, o);
    EXPECT_TRUE((Ct.array() == C.transpose().array()).all()) << metric_name(m);
    o.threads = 2;
    EXPECT_TRUE((cross_distances(cmu16(), a, b, o).array() == C.array()).all()) << metric_name(m);
  }
}

TEST(Pairwise, CrossMatchesScalarMeasures) {
  const RowMatrixXd a = random_poses(odd(), 9, 21, 2.0), b = random_poses(odd(), 26, 22, 2.0);
  for (Metric m : kFast) {
    PairwiseOptions o;
    o.metric = m;
    const Eigen::MatrixXd C = cross_distances(odd(), a, b, o);
    for (int i = 0; i < a.rows(); ++i)
      for (int j = 0; j < b.rows(); ++j) {
        const double ref = scalar(odd(), m, a, i, b, j, o.segments);
        ASSERT_LE(std::abs(C(i, j) - ref), 1e-12 * std::max(1.0, ref)) << metric_name(m) << " " << i << ", " << j;
      }
  }
}

TEST(Pairwise, GeodesicMatchesTheSolver) {
  // Each pair is solved from its lexicographically smaller pose: exactly the
  // solver's answer for that order; the same length either way to the solver's tolerance.
  RowMatrixXd t = cmu_frames("16_35", 10, 5);
  PairwiseOptions o;
  o.metric = Metric::Geodesic;
  o.segments = 6;
  o.threads = 1;
  const Eigen::MatrixXd D = pairwise_distances(cmu16(), t, o);
  EXPECT_TRUE((D.array() == D.transpose().array()).all());
  EXPECT_TRUE((D.diagonal().array() == 0).all());
  GeodesicOptions g;
  g.segments = 6;
  for (int i = 0; i < t.rows(); ++i)
    for (int j = i + 1; j < t.rows(); ++j) {
      const Eigen::VectorXd x = t.row(i).transpose(), y = t.row(j).transpose();
      const bool flip = std::lexicographical_compare(y.data(), y.data() + y.size(), x.data(), x.data() + x.size());
      const double exact = flip ? geodesic(cmu16(), y, x, g).summary.length : geodesic(cmu16(), x, y, g).summary.length;
      EXPECT_EQ(D(i, j), exact) << i << ", " << j;
      const double other = flip ? geodesic(cmu16(), x, y, g).summary.length : geodesic(cmu16(), y, x, g).summary.length;
      EXPECT_NEAR(D(i, j), other, 1e-6 * other);
      // The geodesic is no longer than the straight line.
      EXPECT_LE(D(i, j), geodesic_approx_distance(cmu16(), x, y, 6) * (1 + 1e-12));
    }
  o.threads = 2;
  EXPECT_TRUE((pairwise_distances(cmu16(), t, o).array() == D.array()).all());
  o.threads = 7;
  EXPECT_TRUE((pairwise_distances(cmu16(), t, o).array() == D.array()).all());
  const Eigen::MatrixXd C = cross_distances(cmu16(), t.topRows(2), t.bottomRows(3), o);
  EXPECT_TRUE((C.array() == D.topRightCorner(2, 3).array()).all());
}

// Warm-started tiles (PairwiseOptions::geodesic_warm_start) on consecutive
// frames of two trials: within the stated tolerance of the cold matrix, exactly
// symmetric, the same bits for any thread count; the status counts cover every
// distinct pair once.
TEST(Pairwise, GeodesicWarmStartAgreesWithColdSolves) {
  RowMatrixXd t(14, cmu16().dofs);
  t << cmu_frames("16_35", 10, 7), cmu_frames("16_15", 10, 7);
  PairwiseOptions o;
  o.metric = Metric::Geodesic;
  o.threads = 2;
  std::map<std::string, long> cold_counts, warm_counts;
  o.geodesic_status_counts = &cold_counts;
  const Eigen::MatrixXd C = pairwise_distances(cmu16(), t, o);
  o.geodesic_warm_start = true;
  o.geodesic_status_counts = &warm_counts;
  const Eigen::MatrixXd W = pairwise_distances(cmu16(), t, o);
  EXPECT_TRUE((W.array() == W.transpose().array()).all());
  EXPECT_TRUE((W.diagonal().array() == 0).all());
  // A warm start may settle in another local minimum of E than the line does
  // (tight solves from both starts differ as much, in both directions): here up
  // to 9e-4, on the §3 frames up to 1.2e-3 (docs/limits.md); most pairs agree to
  // the solver's tolerance.
  std::vector<double> rel;
  for (int j = 0; j < t.rows(); ++j)
    for (int i = 0; i < j; ++i) rel.push_back(std::abs(W(i, j) - C(i, j)) / C(i, j));
  std::sort(rel.begin(), rel.end());
  EXPECT_LT(rel.back(), 2e-3);
  EXPECT_LT(rel[rel.size() / 2], 1e-7);
  EXPECT_FALSE((W.array() == C.array()).all());  // the warm start did change the solves
  for (const auto* counts : {&cold_counts, &warm_counts}) {
    long all = 0;
    for (const auto& [status, n] : *counts) all += n;
    EXPECT_EQ(all, 14 * 13 / 2);
    EXPECT_EQ(counts->count("converged") ? counts->at("converged") : 0, all);
  }
  for (int threads : {1, 7}) {
    o.threads = threads;
    std::map<std::string, long> again;
    o.geodesic_status_counts = &again;
    EXPECT_TRUE((pairwise_distances(cmu16(), t, o).array() == W.array()).all()) << threads;
    EXPECT_EQ(again, warm_counts);
  }
  o.geodesic_status_counts = nullptr;
  // Cross matrices warm-start within their tiles as well, for any thread count.
  const Eigen::MatrixXd X = cross_distances(cmu16(), t.topRows(5), t, o);
  o.threads = 2;
  EXPECT_TRUE((cross_distances(cmu16(), t.topRows(5), t, o).array() == X.array()).all());
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < t.rows(); ++j)
      if (i != j) EXPECT_NEAR(X(i, j), C(i, j), 2e-3 * C(i, j)) << i << ", " << j;
  // Per-pair callers cannot warm-start: a pair's value would depend on the pairs before it.
  EXPECT_THROW(PairDistances(cmu16(), t, t, o), UsageError);
  Eigen::MatrixXd block(4, 4);
  EXPECT_THROW(pairwise_block_into(cmu16(), t, MatrixBlock{0, 4, 4, 4}, block, o), UsageError);
}

std::string temp_dir() {
  char tmpl[] = "/tmp/posegeo_pairwise_test_XXXXXX";
  const char* d = mkdtemp(tmpl);
  if (!d) throw std::runtime_error("mkdtemp failed");
  return d;
}

TEST(Pairwise, AngleAndPositionMatchScipyCdist) {
  const RowMatrixXd t = cmu_frames("16_15", 4, 110);
  RowMatrixXd F(t.rows(), 3 * cmu16().joints());
  forward_kinematics_batch(cmu16(), t, F);
  PairwiseOptions o;
  o.metric = Metric::Angle;
  const Eigen::MatrixXd A = pairwise_distances(cmu16(), t, o);
  o.metric = Metric::Position;
  const Eigen::MatrixXd P = pairwise_distances(cmu16(), t, o);
  const std::string dir = temp_dir();
  write_npy(dir + "/theta.npy", t);
  write_npy(dir + "/F.npy", F);
  write_npy(dir + "/A.npy", A);
  write_npy(dir + "/P.npy", P);
  const std::string script = dir + "/check.py";
  std::ofstream(script) << "import sys, numpy as np\n"
                           "from scipy.spatial.distance import cdist\n"
                           "d = sys.argv[1]\n"
                           "for x, m in (('theta', 'A'), ('F', 'P')):\n"
                           "    X = np.load(d + '/' + x + '.npy'); M = np.load(d + '/' + m + '.npy')\n"
                           "    R = cdist(X, X)\n"
                           "    assert M.shape == R.shape and M.dtype == np.float64\n"
                           "    err = np.max(np.abs(M - R) / np.maximum(R, 1.0))\n"
                           "    print(m, err)\n"
                           "    assert err < 1e-13, err\n"
                           "    assert np.array_equal(M, M.T) and np.all(np.diag(M) == 0)\n"
                           "print('ok')\n";
  const std::string out = dir + "/out.txt";
  const int rc = std::system((std::string(POSEGEO_PYTHON3) + " " + script + " " + dir + " > " + out + " 2>&1").c_str());
  std::stringstream text;
  text << std::ifstream(out).rdbuf();
  EXPECT_EQ(rc, 0) << text.str();
  EXPECT_NE(text.str().find("ok"), std::string::npos) << text.str();
  for (const char* f : {"/theta.npy", "/F.npy", "/A.npy", "/P.npy", "/check.py", "/out.txt"})
    std::remove((dir + f).c_str());
  rmdir(dir.c_str());
}

TEST(Pairwise, SizesAtTheEdges) {
  // 0 and 1 poses; sizes around the lane (8), block (24) and tile (96) edges.
  for (Metric m : kFast) {
    PairwiseOptions o;
    o.metric = m;
    EXPECT_EQ(pairwise_distances(cmu16(), RowMatrixXd(0, cmu16().dofs), o).size(), 0);
    const Eigen::MatrixXd one = pairwise_distances(cmu16(), random_poses(cmu16(), 1, 1), o);
    ASSERT_EQ(one.size(), 1);
    EXPECT_EQ(one(0, 0), 0.0);
    EXPECT_EQ(cross_distances(cmu16(), RowMatrixXd(0, cmu16().dofs), random_poses(cmu16(), 3, 1), o).cols(), 3);
  }
  const RowMatrixXd big = random_poses(cmu16(), 98, 4, 1.0);
  for (Metric m : {Metric::Angle, Metric::Position, Metric::Spheres}) {
    PairwiseOptions o;
    o.metric = m;
    const Eigen::MatrixXd D = pairwise_distances(cmu16(), big, o);
    EXPECT_TRUE((D.array() == D.transpose().array()).all());
    for (int i : {0, 23, 24, 95, 96, 97})
      for (int j : {1, 7, 8, 47, 95, 96, 97}) {
        if (i == j) continue;
        EXPECT_NEAR(D(i, j), scalar(cmu16(), m, big, i, big, j, 10), 1e-12 * D(i, j)) << i << ", " << j;
      }
  }
}

TEST(Pairwise, WritesIntoACallersMatrix) {
  const RowMatrixXd t = random_poses(cmu16(), 17, 8);
  PairwiseOptions o;
  o.metric = Metric::GeodesicApprox;
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(17, 17, std::nan(""));
  pairwise_distances_into(cmu16(), t, out, o);
  EXPECT_TRUE((out.array() == pairwise_distances(cmu16(), t, o).array()).all());
  // A block of a larger matrix (outer stride ≠ rows).
  Eigen::MatrixXd big = Eigen::MatrixXd::Constant(30, 40, -1.0);
  cross_distances_into(cmu16(), t.topRows(5), t, big.block(3, 2, 5, 17), o);
  EXPECT_TRUE((big.block(3, 2, 5, 17).array() == out.topRows(5).array()).all());
  EXPECT_EQ(big(2, 2), -1.0);
  EXPECT_EQ(big(8, 2), -1.0);
  EXPECT_EQ(big(3, 19), -1.0);
  Eigen::MatrixXd wrong(16, 17);
  EXPECT_THROW(pairwise_distances_into(cmu16(), t, wrong, o), UsageError);
}

TEST(Pairwise, RejectsBadArguments) {
  const RowMatrixXd t = random_poses(cmu16(), 4, 2);
  PairwiseOptions o;
  EXPECT_THROW(pairwise_distances(cmu16(), random_poses(odd(), 4, 2), o), UsageError);
  EXPECT_THROW(cross_distances(cmu16(), t, random_poses(odd(), 4, 2), o), UsageError);
  o.segments = 0;
  EXPECT_THROW(pairwise_distances(cmu16(), t, o), UsageError);
  o.metric = Metric::Geodesic;
  EXPECT_THROW(pairwise_distances(cmu16(), t, o), UsageError);
  o = {};
  o.threads = -1;
  EXPECT_THROW(pairwise_distances(cmu16(), t, o), UsageError);
  o = {};
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    RowMatrixXd u = t;
    u(2, 5) = bad;
    EXPECT_THROW(pairwise_distances(cmu16(), u, o), UsageError);
    EXPECT_THROW(cross_distances(cmu16(), t, u, o), UsageError);
  }
}

TEST(Pairwise, ProgressFromOneThreadEndingAtTheTotal) {
  const RowMatrixXd t = cmu_frames("16_15", 2, 150);
  const std::size_t total = 150 * 149 / 2;
  for (Metric m : kFast) {
    PairwiseOptions o;
    o.metric = m;
    o.threads = 2;
    std::vector<std::pair<std::size_t, std::size_t>> calls;
    std::atomic<int> other_thread{0};
    const auto caller = std::this_thread::get_id();
    o.progress = [&](std::size_t done, std::size_t all) {
      if (std::this_thread::get_id() != caller) ++other_thread;
      calls.emplace_back(done, all);
    };
    pairwise_distances(cmu16(), t, o);
    EXPECT_EQ(other_thread.load(), 0) << metric_name(m);
    ASSERT_GE(calls.size(), 2u);
    EXPECT_EQ(calls.front(), std::make_pair(std::size_t{0}, total));
    EXPECT_EQ(calls.back(), std::make_pair(total, total));
    for (std::size_t k = 1; k < calls.size(); ++k) {
      EXPECT_GE(calls[k].first, calls[k - 1].first);
      EXPECT_EQ(calls[k].second, total);
    }
  }
}

TEST(Pairwise, ExceptionFromProgressReachesTheCaller) {
  const RowMatrixXd t = random_poses(cmu16(), 40, 9);
  PairwiseOptions o;
  o.threads = 2;
  int calls = 0;
  o.progress = [&](std::size_t done, std::size_t) {
    if (++calls == 1 && done == 0) throw std::runtime_error("stop");
  };
  EXPECT_THROW(pairwise_distances(cmu16(), t, o), std::runtime_error);
}

}  // namespace
}  // namespace posegeo
