#pragma once
// Two-sided Mann–Whitney U test, as scipy.stats.mannwhitneyu(x, y, alternative="two-sided",
// method="auto", use_continuity=True) in scipy 1.10.
#include <vector>

namespace posegeo {

struct MannWhitneyResult {
  double u;     // U of x: #pairs (x > y) + ½ #pairs (x == y)  (scipy's `statistic`)
  double z;     // normal approximation, tie- and continuity-corrected:
                // sign(U − mn/2)·(|U − mn/2| − ½)/σ (0 when U = mn/2 or σ = 0); scipy's p is
                // 2·Q(|z|). Filled in for the exact case too.
  double p;     // two-sided p-value, clipped to [0, 1]
  bool exact;   // true: exact null distribution of U; false: normal approximation
};

// scipy 1.10's method="auto" rule (_mwu_choose_method): exact when NOT both sizes > 8 (i.e.
// min(size) ≤ 8) and there are no ties in x ∪ y; else the normal approximation with
// σ² = m·n/12·((N + 1) − Σ(t³ − t)/(N(N − 1))) and continuity correction ½. The normal tail
// uses std::erfc, so p keeps its relative precision down to ~1e-300.
// Throws std::invalid_argument when a sample is empty or holds a NaN (±inf is allowed).
MannWhitneyResult mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace posegeo
