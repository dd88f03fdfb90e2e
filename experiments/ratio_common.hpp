#pragma once
// What experiment 1 (ratio.cpp) and its analyses (ratio_analyses.cpp) share: the
// pairs of frames, the solves, and the measurements that explain r.
#include <array>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "context.hpp"
#include "posegeo/measures/geodesic.hpp"

namespace posegeo::experiments {

inline constexpr int kRatioSegments = 10;

// `count` pairs of two different frames of a motion with `frames` frames.
std::vector<std::array<int, 2>> draw_pairs(std::mt19937& rng, int frames, int count);
// The geodesic of every pair (N = kRatioSegments), in parallel over pairs.
std::vector<Geodesic> solve_pairs(const Context& ctx, const Skeleton& s, const Motion& m,
                                  const std::vector<std::array<int, 2>>& pairs, GeodesicOptions options = {});
// The `count` dofs that change most between the pair's frames: what the line turns.
nlohmann::json largest_turns(const Skeleton& s, const Motion& m, const std::array<int, 2>& p, int count);

// ratio.per_trial (+ per_trial_summary): every walking trial, `pairs` pairs each;
// the main trial (`main_row`) with its own §3.1 ratios.
nlohmann::json ratio_per_trial(Context& ctx, int main_row, const std::vector<double>& main_ratios, int pairs);
// ratio.solver_effort: the §3.1 pairs by gradient descent stopped after k iterations,
// and the converged solve's ratios.
nlohmann::json ratio_solver_effort(const Context& ctx, const Skeleton& s, const Motion& m,
                                   const std::vector<std::array<int, 2>>& pairs, const std::vector<double>& converged);
// ratio.held_dofs: per group of dofs (arms, legs, spine, extremities), r of the §3.1
// geodesics with that group put back on the line, and of the line with only that
// group taken from the geodesic: which dofs carry the shortening.
nlohmann::json ratio_held_dofs(const Skeleton& s, const Motion& m,
                               const std::vector<std::array<int, 2>>& pairs, const std::vector<Geodesic>& geo);
// geodesic_regularization: the §3.1 pairs without (ε = 0) and with the default ε.
nlohmann::json regularization_effect(const Skeleton& s, const Motion& m,
                                     const std::vector<std::array<int, 2>>& pairs, const std::vector<Geodesic>& bare,
                                     const std::vector<Geodesic>& regularized);

}  // namespace posegeo::experiments
