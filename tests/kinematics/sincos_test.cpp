// The vectorised sin/cos that FK uses, against the C library.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "kinematics/sincos.hpp"

namespace posegeo::detail {
namespace {

// Error in units of 2^-52 (one ulp of 1): the absolute error that matters for
// rotation matrices, whose entries are O(1).
void expect_close(const std::vector<double>& x, double max_ulps1 = 1.0) {
  std::vector<double> s(x.size()), c(x.size());
  sincos_array(x.data(), s.data(), c.data(), static_cast<int>(x.size()));
  const double eps = std::numeric_limits<double>::epsilon();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double rs = std::sin(x[i]), rc = std::cos(x[i]);
    ASSERT_LE(std::abs(s[i] - rs), max_ulps1 * eps) << "sin(" << x[i] << ")";
    ASSERT_LE(std::abs(c[i] - rc), max_ulps1 * eps) << "cos(" << x[i] << ")";
    // And relative: 1e-15 wherever the value is not tiny.
    if (std::abs(rs) > 1e-6) {
      ASSERT_LE(std::abs(s[i] - rs), 1e-15 * std::abs(rs)) << "sin(" << x[i] << ")";
    }
    if (std::abs(rc) > 1e-6) {
      ASSERT_LE(std::abs(c[i] - rc), 1e-15 * std::abs(rc)) << "cos(" << x[i] << ")";
    }
  }
}

TEST(SinCos, MatchesLibmOnRandomAngles) {
  std::mt19937_64 rng(1);
  for (double range : {0.8, 3.2, 10.0, 1e3, 1e5, 1e9, 1e300}) {
    std::uniform_real_distribution<double> u(-range, range);
    std::vector<double> x(20001);  // an odd length: the vector loop's tail too
    for (double& v : x) v = u(rng);
    expect_close(x);
  }
}

TEST(SinCos, MatchesLibmAtMultiplesOfRightAngles) {
  // Whole degrees up to ±100000 (every multiple of 90° among them), as AMC
  // angles are, and the doubles next to k·π/2.
  std::vector<double> x;
  for (int d = -100000; d <= 100000; ++d) x.push_back(d * (std::numbers::pi / 180));
  for (int k = -1000; k <= 1000; ++k) {
    const double v = k * (std::numbers::pi / 2);
    x.push_back(v);
    x.push_back(std::nextafter(v, 1e9));
    x.push_back(std::nextafter(v, -1e9));
  }
  expect_close(x);
}

TEST(SinCos, SmallAndSpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> x{0.0, -0.0, 1e-300, -1e-300, 5e-324, 1e-8, -1e-8, std::numbers::pi / 4,
                        -std::numbers::pi / 4, 1e5, -1e5, std::nextafter(1e5, 2e5)};
  expect_close(x);
  std::vector<double> bad{inf, -inf, std::numeric_limits<double>::quiet_NaN()};
  std::vector<double> s(3), c(3);
  sincos_array(bad.data(), s.data(), c.data(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isnan(s[i]));
    EXPECT_TRUE(std::isnan(c[i]));
  }
}

TEST(SinCos, SameResultWhateverTheArrayLength) {
  // Single-pose and batch FK rely on this.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-50, 50);
  std::vector<double> x(257);
  for (double& v : x) v = u(rng);
  x[100] = 2e6;
  std::vector<double> s(x.size()), c(x.size());
  sincos_array(x.data(), s.data(), c.data(), static_cast<int>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    double si, ci;
    sincos_array(&x[i], &si, &ci, 1);
    ASSERT_EQ(si, s[i]);
    ASSERT_EQ(ci, c[i]);
  }
}

}  // namespace
}  // namespace posegeo::detail
