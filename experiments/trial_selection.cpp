#include "trial_selection.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>

namespace posegeo::experiments {

std::mt19937 make_stream(unsigned seed, Stream stream) {
  return std::mt19937(static_cast<std::uint32_t>(seed + static_cast<unsigned>(stream)));
}

std::uint32_t uniform_below(std::mt19937& rng, std::uint32_t n) {
  if (n == 0) throw std::invalid_argument("uniform_below: n must be positive");
  // 2^32 mod n, computed in 64 bits; words below 2^32 − that are accepted.
  const std::uint64_t range = std::uint64_t{1} << 32;
  const std::uint64_t limit = range - range % n;
  for (;;) {
    const std::uint64_t x = static_cast<std::uint32_t>(rng());
    if (x < limit) return static_cast<std::uint32_t>(x % n);
  }
}

std::vector<int> choose(std::mt19937& rng, int n, int k) {
  if (n < 0 || k < 0 || k > n) throw std::invalid_argument("choose: need 0 <= k <= n");
  std::vector<int> pool(n);
  for (int i = 0; i < n; ++i) pool[i] = i;
  for (int i = 0; i < k; ++i) {
    const int j = i + static_cast<int>(uniform_below(rng, static_cast<std::uint32_t>(n - i)));
    std::swap(pool[i], pool[j]);
  }
  pool.resize(k);
  return pool;
}

std::vector<int> choose_sorted(std::mt19937& rng, const std::vector<int>& candidates, int k) {
  std::vector<int> out;
  for (int i : choose(rng, static_cast<int>(candidates.size()), k)) out.push_back(candidates[i]);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> rows_with_label(const std::vector<ManifestEntry>& manifest, const std::string& label) {
  std::vector<int> rows;
  for (std::size_t i = 0; i < manifest.size(); ++i)
    if (manifest[i].label == label) rows.push_back(static_cast<int>(i));
  return rows;
}

WalkRunSelection select_walk_run(const std::vector<ManifestEntry>& manifest, unsigned seed, int walks,
                                 int runs) {
  WalkRunSelection sel;
  const std::vector<int> w = rows_with_label(manifest, "walk");
  const std::vector<int> r = rows_with_label(manifest, "run");
  if (static_cast<int>(w.size()) < walks || static_cast<int>(r.size()) < runs) {
    sel.skipped = "needs " + std::to_string(walks) + " walk and " + std::to_string(runs) +
                  " run trials (labels walk, run); the data has " + std::to_string(w.size()) +
                  " and " + std::to_string(r.size());
    return sel;
  }
  std::mt19937 rng = make_stream(seed, kWalkRunStream);
  sel.walks = choose_sorted(rng, w, walks);
  sel.runs = choose_sorted(rng, r, runs);
  return sel;
}

WalkRunSelection select_one_person(const std::vector<ManifestEntry>& manifest, unsigned seed,
                                   int per_class, int min_per_class) {
  WalkRunSelection sel;
  // Subjects in order of first appearance, with their walk and run rows.
  std::vector<std::string> order;
  std::map<std::string, std::pair<std::vector<int>, std::vector<int>>> by_subject;
  for (std::size_t i = 0; i < manifest.size(); ++i) {
    const ManifestEntry& e = manifest[i];
    if (e.label != "walk" && e.label != "run") continue;
    if (!by_subject.count(e.subject)) order.push_back(e.subject);
    auto& slot = by_subject[e.subject];
    (e.label == "walk" ? slot.first : slot.second).push_back(static_cast<int>(i));
  }
  std::string best;
  std::size_t best_count = 0;
  for (const std::string& s : order) {
    const auto& [w, r] = by_subject[s];
    const std::size_t m = std::min(w.size(), r.size());
    if (m > best_count) best = s, best_count = m;
  }
  if (static_cast<int>(best_count) < min_per_class) {
    sel.skipped = "needs one person with at least " + std::to_string(min_per_class) +
                  " walk and " + std::to_string(min_per_class) + " run trials; the best has " +
                  std::to_string(best_count) + (best.empty() ? "" : " (subject " + best + ")");
    return sel;
  }
  const int k = std::min<int>(per_class, static_cast<int>(best_count));
  std::mt19937 rng = make_stream(seed, kOnePersonStream);
  sel.subject = best;
  sel.walks = choose_sorted(rng, by_subject[best].first, k);
  sel.runs = choose_sorted(rng, by_subject[best].second, k);
  return sel;
}

TwoPersonsSelection select_two_persons(const std::vector<ManifestEntry>& manifest, unsigned seed) {
  TwoPersonsSelection sel;
  auto group = [&](bool plain_only) {
    std::vector<std::string> order;
    std::map<std::string, std::vector<int>> rows;
    for (std::size_t i = 0; i < manifest.size(); ++i) {
      const ManifestEntry& e = manifest[i];
      if (e.label != "walk" || (plain_only && e.description != "walk")) continue;
      if (!rows.count(e.subject)) order.push_back(e.subject);
      rows[e.subject].push_back(static_cast<int>(i));
    }
    return std::make_pair(order, rows);
  };
  auto [order, rows] = group(true);
  if (order.size() < 2) std::tie(order, rows) = group(false);
  if (order.size() < 2) {
    sel.skipped = "needs walk trials (label walk) of two different persons; the data has " +
                  std::to_string(order.size());
    return sel;
  }
  std::mt19937 rng = make_stream(seed, kTwoPersonsStream);
  for (int s : choose(rng, static_cast<int>(order.size()), 2)) {
    const std::vector<int>& r = rows[order[s]];
    sel.rows.push_back(r[uniform_below(rng, static_cast<std::uint32_t>(r.size()))]);
  }
  return sel;
}

}  // namespace posegeo::experiments
