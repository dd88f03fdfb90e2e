#pragma once
// Seeded, portable choice of trials and pairs. std::uniform_int_distribution and
// std::shuffle differ between standard libraries; std::mt19937's raw output does
// not, so every draw goes through uniform_below (rejection sampling on raw 32-bit
// words) and choose (partial Fisher–Yates). numpy.random.RandomState(seed) gives
// the same raw words, which the tests use as an independent check.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "posegeo/dataset/data_path.hpp"

namespace posegeo::experiments {

// Streams of the experiments: the engine of stream s is std::mt19937(seed + s).
enum Stream : unsigned {
  kRatioStream = 1,
  kTwoPersonsStream = 2,
  kFirstComponentStream = 3,
  kWalkRunStream = 4,
  kOnePersonStream = 5,
  kMeanPoseStream = 6,
  // Streams added later sit at 1000 and up: the seed-sensitivity control draws with
  // seeds S+1 … S+10, whose streams reach S+16, and must not share an engine with them.
  kRatioTrialsStream = 1001,          // ratio.per_trial: the pairs of the other walking trials
  kClassificationDrawsStream = 1010,  // + stratum index (classification_draws.cpp)
};
std::mt19937 make_stream(unsigned seed, Stream stream);

// Uniform integer in [0, n), n ≥ 1: raw words at or above the largest multiple
// of n below 2^32 are drawn again, so every value is equally likely.
std::uint32_t uniform_below(std::mt19937& rng, std::uint32_t n);

// k distinct indices of 0..n−1 (k ≤ n), in the order drawn: the first k steps of
// a Fisher–Yates shuffle, step i swapping i with i + uniform_below(n − i).
std::vector<int> choose(std::mt19937& rng, int n, int k);

// k of `candidates` chosen with `choose`, returned in ascending order (manifest
// order), so lists read like the manifest.
std::vector<int> choose_sorted(std::mt19937& rng, const std::vector<int>& candidates, int k);

// Manifest rows whose label is `label`.
std::vector<int> rows_with_label(const std::vector<ManifestEntry>& manifest, const std::string& label);

// Walk and run trials for experiments 3 and 4.
struct WalkRunSelection {
  std::vector<int> walks, runs;  // manifest rows, ascending
  std::string subject;           // for the one-person control, else empty
  std::string skipped;           // non-empty: why there is no selection
};

// `walks` walk and `runs` run trials (labels `walk`, `run`), any persons.
WalkRunSelection select_walk_run(const std::vector<ManifestEntry>& manifest, unsigned seed, int walks,
                                 int runs);
// Walks and runs of ONE person: the subject with the most min(walks, runs) (ties:
// first in manifest order), up to `per_class` of each; skipped below `min_per_class`.
WalkRunSelection select_one_person(const std::vector<ManifestEntry>& manifest, unsigned seed,
                                   int per_class, int min_per_class);

// One plain walking trial (label `walk`, description "walk" where there is one)
// of each of two different persons chosen at random.
struct TwoPersonsSelection {
  std::vector<int> rows;  // two manifest rows, persons in the order drawn
  std::string skipped;
};
TwoPersonsSelection select_two_persons(const std::vector<ManifestEntry>& manifest, unsigned seed);

}  // namespace posegeo::experiments
