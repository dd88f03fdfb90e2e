#include "posegeo/stats/mann_whitney.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "python_oracle.hpp"

namespace posegeo {
namespace {

TEST(MannWhitney, ScipyDocumentationExample) {
  // scipy.stats.mannwhitneyu docs (Shier 2004): U = 17, exact p = 1/9 (= 0.1111111111111111).
  const MannWhitneyResult r = mann_whitney_u({19, 22, 16, 29, 24}, {20, 11, 17, 12});
  EXPECT_EQ(r.u, 17.0);
  EXPECT_TRUE(r.exact);
  EXPECT_NEAR(r.p, 1.0 / 9.0, 1e-15);
}

TEST(MannWhitney, HandCases) {
  // One value each: U ∈ {0, 1}, each with probability ½; two-sided p = 2·½ clipped to 1.
  EXPECT_EQ(mann_whitney_u({2}, {1}).p, 1.0);
  EXPECT_EQ(mann_whitney_u({2}, {1}).u, 1.0);
  // Complete separation, 3 vs 3: one arrangement of C(6,3) = 20 on each side: p = 2/20.
  const MannWhitneyResult r = mann_whitney_u({4, 5, 6}, {1, 2, 3});
  EXPECT_EQ(r.u, 9.0);
  EXPECT_NEAR(r.p, 0.1, 1e-16);
  // Ties count ½: x = {1, 2}, y = {2, 3}: pairs (1,2) 0, (1,3) 0, (2,2) ½, (2,3) 0.
  EXPECT_EQ(mann_whitney_u({1, 2}, {2, 3}).u, 0.5);
  EXPECT_FALSE(mann_whitney_u({1, 2}, {2, 3}).exact);
  // Everything tied: no evidence at all.
  const MannWhitneyResult tied = mann_whitney_u({1, 1, 1}, {1, 1});
  EXPECT_EQ(tied.p, 1.0);
  EXPECT_EQ(tied.z, 0.0);
  EXPECT_THROW(mann_whitney_u({}, {1}), std::invalid_argument);
  EXPECT_THROW(mann_whitney_u({1, std::nan("")}, {1}), std::invalid_argument);
}

// scipy.stats.mannwhitneyu on each pair of lines (x, y), plus scipy's own choice of method and
// its z (from the private helpers of scipy 1.10's _mannwhitneyu.py).
constexpr const char* kScipyScript = R"(
import sys, numpy as np, scipy
from scipy import stats
from scipy.stats import _mannwhitneyu as mw
assert scipy.__version__.startswith("1.10"), scipy.__version__
lines = open(sys.argv[1]).read().split("\n")
for i in range(0, len(lines) - 1, 2):
    x = np.array([float(t) for t in lines[i].split()])
    y = np.array([float(t) for t in lines[i + 1].split()])
    res = stats.mannwhitneyu(x, y, alternative="two-sided", method="auto")
    xy = np.concatenate([x, y])
    method = mw._mwu_choose_method(len(x), len(y), xy, "auto")
    u1 = res.statistic
    u = max(u1, len(x) * len(y) - u1)
    z = mw._get_mwu_z(u, len(x), len(y), stats.rankdata(xy), continuity=True)
    print(repr(float(u1)), repr(float(res.pvalue)), int(method == "exact"), repr(float(z)))
)";

struct Case {
  std::vector<double> x, y;
  std::string name;
};

std::vector<double> normal_sample(std::mt19937_64& rng, int n, double mean, double sd,
                                  double round_to = 0) {
  std::normal_distribution<double> g(mean, sd);
  std::vector<double> v(n);
  for (double& a : v) {
    a = g(rng);
    if (round_to > 0) a = std::round(a / round_to) * round_to;
  }
  return v;
}

TEST(MannWhitney, MatchesScipy) {
  std::mt19937_64 rng(2024);
  std::vector<Case> cases;
  for (auto [n1, n2] : std::vector<std::pair<int, int>>{
           {1, 1}, {1, 5}, {3, 4}, {5, 7}, {7, 7}, {8, 8}, {8, 9}, {2, 20}, {8, 40}, {30, 6}})
    cases.push_back({normal_sample(rng, n1, 0.5, 1), normal_sample(rng, n2, 0, 1),
                     "exact " + std::to_string(n1) + "," + std::to_string(n2)});
  cases.push_back({normal_sample(rng, 9, 0.8, 1), normal_sample(rng, 9, 0, 1), "9,9 asymptotic"});
  cases.push_back({normal_sample(rng, 6, 1, 1, 0.5), normal_sample(rng, 5, 0, 1, 0.5), "small ties"});
  cases.push_back({normal_sample(rng, 40, 0.3, 1, 0.25), normal_sample(rng, 55, 0, 1, 0.25), "ties"});
  cases.push_back({normal_sample(rng, 251, 0.2, 1), normal_sample(rng, 251, 0, 1), "large"});
  cases.push_back({normal_sample(rng, 300, 0, 1), normal_sample(rng, 200, 0, 1), "null"});
  {
    std::vector<double> x, y;
    for (int i = 0; i < 300; ++i) x.push_back(1000 + i), y.push_back(i * 0.5);
    cases.push_back({x, y, "separated (p ~ 1e-100)"});
  }
  {
    std::vector<double> x{1, 2, 3}, y{4, 5, 6, 7, 8, 9, 10, 11, 12};
    cases.push_back({x, y, "separated exact 3,9"});
  }
  std::ostringstream in;
  in.precision(17);
  for (const Case& c : cases) {
    for (double v : c.x) in << v << " ";
    in << "\n";
    for (double v : c.y) in << v << " ";
    in << "\n";
  }
  const std::vector<double> v = test::parse_numbers(test::run_python(kScipyScript, {in.str()}));
  ASSERT_EQ(v.size(), 4 * cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const MannWhitneyResult r = mann_whitney_u(cases[i].x, cases[i].y);
    const double u = v[4 * i], p = v[4 * i + 1], z = v[4 * i + 3];
    const bool exact = v[4 * i + 2] != 0;
    SCOPED_TRACE(cases[i].name);
    EXPECT_EQ(r.u, u);
    EXPECT_EQ(r.exact, exact);
    EXPECT_NEAR(r.p, p, 1e-12 * p + 1e-300);
    if (r.u != cases[i].x.size() * cases[i].y.size() / 2.0) {
      EXPECT_NEAR(std::abs(r.z), z, 1e-12 * std::abs(z));
    }
    EXPECT_EQ(r.z > 0, r.u > cases[i].x.size() * cases[i].y.size() / 2.0 + 0.5);
  }
}

}  // namespace
}  // namespace posegeo
