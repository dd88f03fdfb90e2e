// Experiment 1's measurements beyond the paper (ratio_common.hpp): why our
// smallest r differs from the paper's 0.94, and what the regularisation changes.
#include <algorithm>
#include <cmath>

#include "experiments.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "ratio_common.hpp"

namespace posegeo::experiments {

std::vector<std::array<int, 2>> draw_pairs(std::mt19937& rng, int frames, int count) {
  std::vector<std::array<int, 2>> pair(count);
  for (auto& p : pair) {
    p[0] = static_cast<int>(uniform_below(rng, frames));
    p[1] = static_cast<int>(uniform_below(rng, frames - 1));
    if (p[1] >= p[0]) ++p[1];  // two different frames
  }
  return pair;
}

std::vector<Geodesic> solve_pairs(const Context& ctx, const Skeleton& s, const Motion& m,
                                  const std::vector<std::array<int, 2>>& pair, GeodesicOptions go) {
  go.segments = kRatioSegments;
  const int n = static_cast<int>(pair.size());
  std::vector<Geodesic> geo(n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(ctx.threads)
  for (int k = 0; k < n; ++k)
    geo[k] = geodesic(s, m.theta.row(pair[k][0]).transpose(), m.theta.row(pair[k][1]).transpose(), go);
  return geo;
}

// The dofs that change most between two frames: what the straight line turns.
nlohmann::json largest_turns(const Skeleton& s, const Motion& m, const std::array<int, 2>& p, int count) {
  const std::vector<std::string> names = s.dof_names();
  std::vector<int> order(s.dofs);
  for (int k = 0; k < s.dofs; ++k) order[k] = k;
  auto delta = [&](int k) { return std::abs(m.theta(p[0], k) - m.theta(p[1], k)); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return delta(a) > delta(b); });
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < std::min(count, s.dofs); ++i)
    out.push_back({{"dof", names[order[i]]}, {"degrees", delta(order[i]) * 180.0 / 3.14159265358979323846}});
  return out;
}

namespace {

std::vector<double> ratios_of(const std::vector<Geodesic>& g) {
  std::vector<double> r;
  for (const Geodesic& x : g) r.push_back(x.summary.ratio);
  return r;
}

double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// The mean of the minima of consecutive blocks of `block` values (the bias of a
// minimum over fewer pairs); NaN when there is not one whole block.
double mean_block_min(const std::vector<double>& v, std::size_t block) {
  std::vector<double> mins;
  for (std::size_t i = 0; i + block <= v.size(); i += block)
    mins.push_back(*std::min_element(v.begin() + static_cast<long>(i), v.begin() + static_cast<long>(i + block)));
  return mins.empty() ? std::nan("") : mean(mins);
}

// Dofs of the bones whose name (without its l/r side) is one of `names`.
std::vector<int> dofs_of_bones(const Skeleton& s, std::initializer_list<const char*> names) {
  std::vector<int> dofs;
  for (const Bone& b : s.bones) {
    std::string base = b.name;
    if (base.size() > 1 && (base[0] == 'l' || base[0] == 'r')) base = base.substr(1);
    bool match = false;
    for (const char* n : names) match |= base == n || b.name == n;
    if (match)
      for (std::size_t k = 0; k < b.dofs.size(); ++k) dofs.push_back(b.dof_offset + static_cast<int>(k));
  }
  std::sort(dofs.begin(), dofs.end());
  return dofs;
}

}  // namespace

nlohmann::json ratio_per_trial(Context& ctx, int main_row, const std::vector<double>& main_ratios, int pairs) {
  DataSet& data = *ctx.data;
  std::vector<int> rows;
  for (int r : rows_with_label(data.manifest(), "walk"))
    if (data.entry(r).frames >= 2) rows.push_back(r);
  std::mt19937 rng = make_stream(ctx.options.seed, kRatioTrialsStream);
  if (ctx.options.quick) {  // a smoke test: 4 trials besides the main one
    std::vector<int> others;
    for (int r : rows)
      if (r != main_row) others.push_back(r);
    rows = choose_sorted(rng, others, std::min<int>(4, static_cast<int>(others.size())));
    rows.insert(std::upper_bound(rows.begin(), rows.end(), main_row), main_row);
  }
  data.load(rows, ctx.threads);
  // One flat list of solves over all trials, for an even load over threads.
  struct Task {
    int trial;
    std::array<int, 2> pair;
  };
  std::vector<Task> tasks;
  for (std::size_t t = 0; t < rows.size(); ++t) {
    if (rows[t] == main_row || data.motion(rows[t]).frames() < 2) continue;
    for (const auto& p : draw_pairs(rng, data.motion(rows[t]).frames(), pairs))
      tasks.push_back({static_cast<int>(t), p});
  }
  ctx.say("  " + std::to_string(tasks.size()) + " more geodesics: " + std::to_string(pairs) + " pairs in each of " +
          std::to_string(rows.size()) + " walking trials");
  std::vector<double> r(tasks.size());
  GeodesicOptions go;
  go.segments = kRatioSegments;
#pragma omp parallel for schedule(dynamic, 4) num_threads(ctx.threads)
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const int row = rows[tasks[i].trial];
    const Motion& m = data.motion(row);
    r[i] = geodesic(data.skeleton_of_loaded(row), m.theta.row(tasks[i].pair[0]).transpose(),
                    m.theta.row(tasks[i].pair[1]).transpose(), go)
               .summary.ratio;
  }
  std::vector<std::vector<double>> by_trial(rows.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) by_trial[tasks[i].trial].push_back(r[i]);
  nlohmann::json list = nlohmann::json::array();
  std::vector<double> minima, block_minima, whole_minima;
  int reaching = 0;
  for (std::size_t t = 0; t < rows.size(); ++t) {
    const std::vector<double>& v = rows[t] == main_row ? main_ratios : by_trial[t];
    if (v.empty()) continue;
    const double mn = min_of(v), b25 = mean_block_min(v, 25);
    minima.push_back(mn);
    reaching += mn >= 0.94 ? 1 : 0;
    if (std::isfinite(b25)) block_minima.push_back(b25), whole_minima.push_back(mn);
    list.push_back({{"trial", data.entry(rows[t]).trial},
                    {"pairs", static_cast<int>(v.size())},
                    {"min", mn},
                    {"median", quantile(v, 0.5)},
                    {"min_of_25", std::isfinite(b25) ? nlohmann::json(b25) : nlohmann::json(nullptr)}});
  }
  nlohmann::json summary = {{"trials", static_cast<int>(minima.size())},
                            {"pairs", pairs},
                            {"reaching", reaching},
                            {"median_of_minima", quantile(minima, 0.5)},
                            {"min_of_minima", quantile(minima, 0)},
                            {"max_of_minima", quantile(minima, 1)}};
  if (!block_minima.empty()) summary["mean_min_of_25"] = mean(block_minima), summary["mean_min"] = mean(whole_minima);
  write_figure_data(ctx, "ratio_trials.json",
                    {{"per_trial", list}, {"pairs", pairs}, {"main_trial", data.entry(main_row).trial}});
  return {{"per_trial", list}, {"per_trial_summary", summary}};
}

nlohmann::json ratio_solver_effort(const Context& ctx, const Skeleton& s, const Motion& m,
                                   const std::vector<std::array<int, 2>>& pairs, const std::vector<double>& converged) {
  nlohmann::json out = nlohmann::json::array();
  for (int k : {5, 10, 20, 50, 200}) {
    GeodesicOptions go;
    go.solver = GeodesicSolver::GradientDescent;
    go.max_iterations = k;
    // Exactly k iterations: no tolerance ends the descent earlier.
    go.function_tolerance = go.gradient_tolerance = go.parameter_tolerance = 0;
    const std::vector<double> r = ratios_of(solve_pairs(ctx, s, m, pairs, go));
    out.push_back({{"iterations", k}, {"min", min_of(r)}, {"median", quantile(r, 0.5)}});
  }
  out.push_back({{"iterations", "converged"}, {"min", min_of(converged)}, {"median", quantile(converged, 0.5)}});
  return out;
}

nlohmann::json ratio_held_dofs(const Skeleton& s, const Motion& m,
                               const std::vector<std::array<int, 2>>& pairs, const std::vector<Geodesic>& geo) {
  struct Group {
    const char* name;
    std::vector<int> dofs;
  };
  const std::vector<Group> groups{
      {"arms (clavicles to fingers)",
       dofs_of_bones(s, {"clavicle", "humerus", "radius", "wrist", "hand", "fingers", "thumb"})},
      {"legs (hips to toes)", dofs_of_bones(s, {"hipjoint", "femur", "tibia", "foot", "toes"})},
      {"spine and head", dofs_of_bones(s, {"lowerback", "upperback", "thorax", "lowerneck", "upperneck", "head"})},
      {"extremities (wrists, hands, fingers, thumbs, toes)",
       dofs_of_bones(s, {"wrist", "hand", "fingers", "thumb", "toes"})}};
  const std::vector<std::string> names = s.dof_names();
  std::vector<double> r_free;
  for (const Geodesic& g : geo) r_free.push_back(g.summary.ratio);
  const int worst = static_cast<int>(std::min_element(r_free.begin(), r_free.end()) - r_free.begin());
  nlohmann::json list = nlohmann::json::array();
  std::string best_group;
  double best_back = -1, best_back_value = 0;
  for (const Group& g : groups) {
    if (g.dofs.empty()) continue;
    // Per pair: the geodesic with the group's dofs put back on the line ("held"),
    // and the line with only the group's dofs taken from the geodesic ("alone").
    std::vector<double> held, alone;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const RowMatrixXd line =
          straight_line(m.theta.row(pairs[i][0]).transpose(), m.theta.row(pairs[i][1]).transpose(), kRatioSegments);
      RowMatrixXd h = geo[i].curve, a = line;
      for (int k : g.dofs) h.col(k) = line.col(k), a.col(k) = geo[i].curve.col(k);
      const double L = geo[i].summary.line_length;
      held.push_back(L > 0 ? curve_length(s, h) / L : 1.0);
      alone.push_back(L > 0 ? curve_length(s, a) / L : 1.0);
    }
    std::vector<std::string> dn;
    for (int k : g.dofs) dn.push_back(names[k]);
    list.push_back({{"group", g.name},
                    {"dofs", dn},
                    {"min_held", min_of(held)},
                    {"median_held", quantile(held, 0.5)},
                    {"worst_pair_held", held[worst]},
                    {"min_alone", min_of(alone)},
                    {"worst_pair_alone", alone[worst]}});
    if (held[worst] - r_free[worst] > best_back)
      best_back = held[worst] - r_free[worst], best_group = g.name, best_back_value = held[worst];
  }
  nlohmann::json out = {{"groups", list}, {"worst_pair", pairs[worst]}, {"worst_pair_ratio", r_free[worst]}};
  if (best_back >= 0) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "In the pair with the smallest r (%.3f), putting the %s back on the straight line undoes most of "
                  "the shortening (r %.3f): that is where the geodesic leaves the line.",
                  r_free[worst], best_group.c_str(), best_back_value);
    out["explanation"] = buf;
  }
  return out;
}

nlohmann::json regularization_effect(const Skeleton& s, const Motion& m,
                                     const std::vector<std::array<int, 2>>& pairs, const std::vector<Geodesic>& bare,
                                     const std::vector<Geodesic>& regularized) {
  // A dof is flat for a pair where its column of J at the pair's midpoint has a
  // squared norm below 1e-3 of the mean column's: it moves F almost not at all.
  constexpr double kFlat = 1e-3;
  const std::vector<std::string> names = s.dof_names();
  double change = 0;
  struct Largest {
    double value = 0;
    int dof = -1;
    void take(double v, int d) {
      if (v > value) value = v, dof = d;
    }
  } flat_before, flat_after, all_before, all_after;
  std::vector<double> flat_med_before, flat_med_after;
  std::vector<std::string> flat_names;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double l0 = bare[i].summary.length, l1 = regularized[i].summary.length;
    if (l0 > 0) change = std::max(change, std::abs(l1 - l0) / l0);
    const Eigen::VectorXd a = m.theta.row(pairs[i][0]).transpose(), b = m.theta.row(pairs[i][1]).transpose();
    const RowMatrixXd line = straight_line(a, b, kRatioSegments);
    const Eigen::VectorXd g = jacobian(s, 0.5 * (a + b)).colwise().squaredNorm().transpose();
    const Eigen::ArrayXd e0 = (bare[i].curve - line).cwiseAbs().colwise().maxCoeff().transpose().array();
    const Eigen::ArrayXd e1 = (regularized[i].curve - line).cwiseAbs().colwise().maxCoeff().transpose().array();
    double f0 = 0, f1 = 0;
    for (int k = 0; k < s.dofs; ++k) {
      all_before.take(e0[k], k);
      all_after.take(e1[k], k);
      if (g[k] < kFlat * g.mean()) {
        flat_before.take(e0[k], k);
        flat_after.take(e1[k], k);
        f0 = std::max(f0, e0[k]);
        f1 = std::max(f1, e1[k]);
        if (std::find(flat_names.begin(), flat_names.end(), names[k]) == flat_names.end()) flat_names.push_back(names[k]);
      }
    }
    flat_med_before.push_back(f0);
    flat_med_after.push_back(f1);
  }
  auto name = [&](const Largest& l) { return l.dof >= 0 ? names[l.dof] : std::string(); };
  const std::vector<double> r0 = ratios_of(bare), r1 = ratios_of(regularized);
  return {{"epsilon", GeodesicOptions{}.regularization},
          {"pairs", static_cast<int>(pairs.size())},
          {"max_relative_length_change", change},
          {"flat_rule", "dofs whose column of J at the pair's midpoint has a squared norm below 1e-3 of the mean "
                        "column's"},
          {"flat_dofs", flat_names},
          {"largest_dof_excursion", {{"before", flat_before.value}, {"after", flat_after.value}}},
          {"largest_dof_before", name(flat_before)},
          {"largest_dof_after", name(flat_after)},
          {"median_excursion_before", flat_med_before.empty() ? 0.0 : quantile(flat_med_before, 0.5)},
          {"median_excursion_after", flat_med_after.empty() ? 0.0 : quantile(flat_med_after, 0.5)},
          {"largest_excursion_any_dof", {{"before", all_before.value}, {"after", all_after.value},
                                         {"dof_before", name(all_before)}, {"dof_after", name(all_after)}}},
          {"min_ratio_before", min_of(r0)},
          {"min_ratio_after", min_of(r1)},
          {"median_ratio_before", quantile(r0, 0.5)},
          {"median_ratio_after", quantile(r1, 0.5)}};
}

}  // namespace posegeo::experiments
