// Seeded trial selection: portable (checked against numpy's MT19937 raw words and an
// independent Python implementation of the same sampling rule), deterministic for a
// seed, different for another seed.
#include "experiments/trial_selection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include "posegeo/dataset/data_path.hpp"

namespace posegeo::experiments {
namespace {

std::string run_python(const std::string& code) {
  const std::string cmd = std::string(POSEGEO_PYTHON3) + " -c \"" + code + "\"";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return {};
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe.get())) out.append(buf.data(), n);
  return out;
}

TEST(TrialSelection, RawStreamIsMt19937) {
  // The 10000th output of a default-seeded mt19937 is fixed by the C++ standard.
  std::mt19937 rng;
  rng.discard(9999);
  EXPECT_EQ(rng(), 4123659995u);
  std::mt19937 a = make_stream(2012, kRatioStream);
  std::mt19937 b(2013);
  EXPECT_EQ(a(), b());
}

TEST(TrialSelection, UniformBelowIsInRangeAndCoversIt) {
  std::mt19937 rng(7);
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const std::uint32_t x = uniform_below(rng, 7);
    ASSERT_LT(x, 7u);
    ++hits[x];
  }
  for (int h : hits) EXPECT_GT(h, 800);  // expected 1000 each; 800 is > 6 sigma away
  EXPECT_EQ(uniform_below(rng, 1), 0u);
  EXPECT_THROW(uniform_below(rng, 0), std::invalid_argument);
}

TEST(TrialSelection, ChooseMatchesIndependentPythonImplementation) {
  // numpy.random.RandomState(seed) seeds MT19937 exactly as std::mt19937(seed), and
  // randint(0, 2**32, dtype=uint32) returns its raw words; the sampling rule is
  // re-implemented there from its description.
  const std::string py =
      "import numpy as np\n"
      "rs = np.random.RandomState(4242)\n"
      "def raw(): return int(rs.randint(0, 2**32, dtype=np.uint32))\n"
      "def below(n):\n"
      "    lim = 2**32 - (2**32 % n)\n"
      "    while True:\n"
      "        x = raw()\n"
      "        if x < lim: return x % n\n"
      "pool = list(range(81))\n"
      "for i in range(10):\n"
      "    j = i + below(81 - i)\n"
      "    pool[i], pool[j] = pool[j], pool[i]\n"
      "print(' '.join(map(str, pool[:10])))\n"
      "print(' '.join(str(below(n)) for n in (3, 1000, 2**31 + 5, 2**32 - 1)))\n";
  std::string quoted;
  for (char c : py) quoted += c == '"' ? std::string("\\\"") : std::string(1, c);
  const std::string out = run_python(quoted);
  ASSERT_FALSE(out.empty()) << "python (" << POSEGEO_PYTHON3 << ") with numpy is needed for this check";
  std::istringstream in(out);
  std::mt19937 rng(4242);
  for (int v : choose(rng, 81, 10)) {
    int expected = -1;
    in >> expected;
    EXPECT_EQ(v, expected);
  }
  for (std::uint32_t n : {3u, 1000u, 2147483653u, 4294967295u}) {
    long long expected = -1;
    in >> expected;
    EXPECT_EQ(static_cast<long long>(uniform_below(rng, n)), expected) << "n = " << n;
  }
}

TEST(TrialSelection, ChooseGivesDistinctIndices) {
  std::mt19937 rng(1);
  for (int k : {0, 1, 5, 20}) {
    const std::vector<int> c = choose(rng, 20, k);
    ASSERT_EQ(static_cast<int>(c.size()), k);
    EXPECT_EQ(std::set<int>(c.begin(), c.end()).size(), c.size());
    for (int x : c) EXPECT_TRUE(x >= 0 && x < 20);
  }
  EXPECT_THROW(choose(rng, 3, 4), std::invalid_argument);
}

std::vector<ManifestEntry> manifest() { return read_manifest(find_data_dir()); }

TEST(TrialSelection, WalkRunIsDeterministicAndFollowsTheSeed) {
  const auto m = manifest();
  const WalkRunSelection a = select_walk_run(m, 2012, 10, 10);
  const WalkRunSelection b = select_walk_run(m, 2012, 10, 10);
  const WalkRunSelection c = select_walk_run(m, 2013, 10, 10);
  ASSERT_TRUE(a.skipped.empty()) << a.skipped;
  EXPECT_EQ(a.walks, b.walks);
  EXPECT_EQ(a.runs, b.runs);
  EXPECT_TRUE(a.walks != c.walks || a.runs != c.runs);
  ASSERT_EQ(a.walks.size(), 10u);
  ASSERT_EQ(a.runs.size(), 10u);
  EXPECT_TRUE(std::is_sorted(a.walks.begin(), a.walks.end()));
  EXPECT_EQ(std::set<int>(a.walks.begin(), a.walks.end()).size(), 10u);
  for (int r : a.walks) EXPECT_EQ(m[r].label, "walk");
  for (int r : a.runs) EXPECT_EQ(m[r].label, "run");
  EXPECT_FALSE(select_walk_run(m, 2012, 10, 36).skipped.empty());  // only 35 runs
}

TEST(TrialSelection, OnePersonPicksSubject16) {
  const auto m = manifest();
  const WalkRunSelection a = select_one_person(m, 2012, 10, 2);
  ASSERT_TRUE(a.skipped.empty()) << a.skipped;
  EXPECT_EQ(a.subject, "16");  // 26 walks and 23 runs; the next best has 1 of each
  ASSERT_EQ(a.walks.size(), 10u);
  for (int r : a.walks) EXPECT_TRUE(m[r].subject == "16" && m[r].label == "walk");
  for (int r : a.runs) EXPECT_TRUE(m[r].subject == "16" && m[r].label == "run");
  EXPECT_NE(a.walks, select_one_person(m, 99, 10, 2).walks);
  EXPECT_FALSE(select_one_person(m, 2012, 10, 24).skipped.empty());
}

TEST(TrialSelection, TwoPersonsAreDifferentPlainWalkers) {
  const auto m = manifest();
  std::set<std::vector<int>> seen;
  for (unsigned seed : {2012u, 1u, 2u, 3u}) {
    const TwoPersonsSelection s = select_two_persons(m, seed);
    ASSERT_TRUE(s.skipped.empty());
    ASSERT_EQ(s.rows.size(), 2u);
    EXPECT_NE(m[s.rows[0]].subject, m[s.rows[1]].subject);
    for (int r : s.rows) EXPECT_EQ(m[r].description, "walk");
    EXPECT_EQ(s.rows, select_two_persons(m, seed).rows);
    seen.insert(s.rows);
  }
  EXPECT_GT(seen.size(), 1u);
  std::vector<ManifestEntry> one;
  for (const auto& e : m)
    if (e.subject == "16") one.push_back(e);
  EXPECT_FALSE(select_two_persons(one, 2012).skipped.empty());
}

}  // namespace
}  // namespace posegeo::experiments
