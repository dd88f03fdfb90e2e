#include "posegeo/learn/mds.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "python_oracle.hpp"

namespace posegeo {
namespace {

using test::euclidean_distances;

Eigen::MatrixXd random_points(int n, int d, unsigned seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, scale);
  Eigen::MatrixXd X(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) X(i, j) = g(rng);
  return X;
}

// Max |‖y_i − y_j‖ − D_ij| over all pairs.
double embedding_error(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& D) {
  return (euclidean_distances(Y) - D).cwiseAbs().maxCoeff();
}

// Points on the unit sphere within a cap, great-circle distances: a non-Euclidean D.
Eigen::MatrixXd sphere_distances(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> X(n);
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 1.5 * u(rng), phi = 2 * M_PI * u(rng), r = std::sqrt(1 - z * z);
    X[i] << r * std::cos(phi), r * std::sin(phi), z;
  }
  Eigen::MatrixXd D(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) D(i, j) = std::atan2(X[i].cross(X[j]).norm(), X[i].dot(X[j]));
  return D;
}

TEST(ClassicalMds, CollinearPointsAreRecoveredWithShareOne) {
  Eigen::VectorXd x(6);
  x << 0, 1, 3, 7, 12, 20;
  Eigen::MatrixXd D(6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) D(i, j) = std::abs(x[i] - x[j]);
  const MdsResult r = classical_mds(D, 2);
  const Eigen::VectorXd centred = x.array() - x.mean();
  // λ1 = Σ (x − x̄)², λ2 = 0; the coordinate is x − x̄ up to sign; the sign rule makes the
  // largest |entry| (20 − 43/6) positive.
  EXPECT_NEAR(r.eigenvalues[0], centred.squaredNorm(), 1e-10);
  EXPECT_NEAR(r.eigenvalues[1], 0.0, 1e-10);
  EXPECT_LT((r.coordinates.col(0) - centred).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(r.coordinates.col(1).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_NEAR(r.first_component_share, 1.0, 1e-12);
  EXPECT_NEAR(first_component_share(D), 1.0, 1e-12);
  EXPECT_LT(embedding_error(r.coordinates, D), 1e-9);
}

TEST(ClassicalMds, PlanarConfigurationRecoveredUpToRotation) {
  const Eigen::MatrixXd X = random_points(30, 2, 7, 3.0);
  const Eigen::MatrixXd D = euclidean_distances(X);
  const MdsResult r = classical_mds(D, 2);
  EXPECT_LT(embedding_error(r.coordinates, D), 1e-10);
  // The non-zero eigenvalues of B = X̃X̃ᵀ are those of the 2×2 scatter X̃ᵀX̃ (closed form).
  const Eigen::MatrixXd Xc = X.rowwise() - X.colwise().mean();
  const Eigen::Matrix2d C = Xc.transpose() * Xc;
  const double tr = C.trace(), det = C.determinant();
  const double l1 = tr / 2 + std::sqrt(tr * tr / 4 - det), l2 = tr / 2 - std::sqrt(tr * tr / 4 - det);
  EXPECT_NEAR(r.eigenvalues[0], l1, 1e-9 * l1);
  EXPECT_NEAR(r.eigenvalues[1], l2, 1e-9 * l1);
  EXPECT_NEAR(r.first_component_share, l1 / (l1 + l2), 1e-12);
  // The embedding is centred and its coordinates uncorrelated (principal axes).
  EXPECT_LT(r.coordinates.colwise().sum().cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(r.coordinates.col(0).dot(r.coordinates.col(1)), 0.0, 1e-8);
}

TEST(ClassicalMds, LanczosPathRecoversThreeDimensionalPoints) {
  const Eigen::MatrixXd X = random_points(150, 3, 11);  // n > 64: Spectra for the top pairs
  const Eigen::MatrixXd D = euclidean_distances(X);
  const MdsResult r = classical_mds(D, 3);
  EXPECT_LT(embedding_error(r.coordinates, D), 1e-9);
  const MdsResult r2 = classical_mds(D, 2);
  EXPECT_LT((r2.coordinates - r.coordinates.leftCols(2)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(ClassicalMds, SignConventionLargestEntryPositive) {
  const MdsResult r = classical_mds(sphere_distances(90, 3), 4);
  for (int c = 0; c < 4; ++c) {
    Eigen::Index at = 0;
    r.coordinates.col(c).cwiseAbs().maxCoeff(&at);
    EXPECT_GT(r.coordinates(at, c), 0.0) << "column " << c;
  }
}

TEST(ClassicalMds, ShareFunctionMatchesMdsExactly) {
  for (int n : {5, 70, 300}) {
    const Eigen::MatrixXd D = sphere_distances(n, 20 + n);
    EXPECT_EQ(first_component_share(D), classical_mds(D, 2).first_component_share) << n;
  }
}

TEST(ClassicalMds, DegenerateInputs) {
  const MdsResult one = classical_mds(Eigen::MatrixXd::Zero(1, 1), 1);
  EXPECT_EQ(one.coordinates(0, 0), 0.0);
  EXPECT_EQ(one.first_component_share, 0.0);
  EXPECT_EQ(first_component_share(Eigen::MatrixXd::Zero(4, 4)), 0.0);
  EXPECT_THROW(classical_mds(Eigen::MatrixXd::Zero(3, 2)), std::invalid_argument);
  EXPECT_THROW(classical_mds(Eigen::MatrixXd::Zero(0, 0)), std::invalid_argument);
  EXPECT_THROW(classical_mds(Eigen::MatrixXd::Zero(3, 3), 4), std::invalid_argument);
  EXPECT_THROW(classical_mds(Eigen::MatrixXd::Zero(3, 3), 0), std::invalid_argument);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(3, 3);
  bad(0, 1) = std::nan("");
  EXPECT_THROW(first_component_share(bad), std::invalid_argument);
}

// numpy.linalg.eigh of the double-centred matrix, computed in Python from D alone.
constexpr const char* kEighScript = R"(
import sys, numpy as np
n = int(open(sys.argv[3]).read())
D = np.fromfile(sys.argv[1], dtype="<f8").reshape(n, n)
J = np.eye(n) - np.ones((n, n)) / n
B = -0.5 * J @ (D ** 2) @ J
w, V = np.linalg.eigh(B)
w, V = w[::-1], V[:, ::-1]
k = int(open(sys.argv[2]).read())
for i in range(k):
    v = V[:, i] * np.sign(V[np.argmax(np.abs(V[:, i])), i])
    print(repr(w[i]))
    print(" ".join(repr(c) for c in v * np.sqrt(max(w[i], 0))))
print(repr(w[0] / w[w > 0].sum()))
print(repr(w.min()), int((w < 0).sum()))
)";

void check_against_numpy(const Eigen::MatrixXd& D, int dims, double share_tol) {
  const auto n = static_cast<int>(D.rows());
  const std::vector<double> v =
      test::parse_numbers(test::run_python(kEighScript, {test::to_binary(D), std::to_string(dims), std::to_string(n)}));
  ASSERT_EQ(v.size(), static_cast<std::size_t>(dims * (n + 1) + 3));
  const auto t0 = std::chrono::steady_clock::now();
  const MdsResult r = classical_mds(D, dims);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double scale = v[0];
  for (int c = 0; c < dims; ++c) {
    const double* row = &v[c * (n + 1)];
    EXPECT_NEAR(r.eigenvalues[c], row[0], 1e-10 * scale) << "eigenvalue " << c;
    double err = 0;
    for (int i = 0; i < n; ++i) err = std::max(err, std::abs(r.coordinates(i, c) - row[1 + i]));
    EXPECT_LT(err, 1e-6 * std::sqrt(scale)) << "coordinate column " << c;
  }
  const double share = v[dims * (n + 1)];
  EXPECT_NEAR(r.first_component_share, share, share_tol * share);
  EXPECT_NEAR(first_component_share(D), share, share_tol * share);
  std::cout << "  n=" << n << " numpy: min eigenvalue " << v[dims * (n + 1) + 1] << ", "
            << v[dims * (n + 1) + 2] << " negative; share " << share << ", ours "
            << r.first_component_share << " (" << seconds << " s)\n";
}

TEST(ClassicalMds, EigenpairsMatchNumpyNonEuclidean) {
  check_against_numpy(sphere_distances(40, 5), 3, 1e-12);   // dense path
  check_against_numpy(sphere_distances(200, 6), 3, 1e-12);  // Spectra top pairs, dense share
  // City-block distances: strongly non-Euclidean (about half the spectrum negative).
  const Eigen::MatrixXd X = random_points(120, 5, 9);
  Eigen::MatrixXd L1(120, 120);
  for (int i = 0; i < 120; ++i)
    for (int j = 0; j < 120; ++j) L1(i, j) = (X.row(i) - X.row(j)).cwiseAbs().sum();
  check_against_numpy(L1, 2, 1e-12);
}

TEST(ClassicalMds, LargeShareMatchesNumpy) {
  // n > kMdsDenseShareLimit: Σλ⁺ from trace and the negative eigenvalues (Lanczos), or the
  // dense fallback for a spectrum with too many negative eigenvalues.
  const int n = kMdsDenseShareLimit + 100;
  check_against_numpy(sphere_distances(n, 8), 2, 1e-10);
  const Eigen::MatrixXd X = random_points(n, 8, 10);
  check_against_numpy(euclidean_distances(X), 2, 1e-10);
}

}  // namespace
}  // namespace posegeo
