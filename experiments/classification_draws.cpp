// §3.3 over hundreds of random draws of 10 + 10 trials (classification_draws.hpp):
// the distribution of the sequence and frame accuracies per measure, how often
// geodesic-approx and angle differ by 10 points or more either way, how often the
// paper's exact pair (90 % vs 100 %) comes out; for the protocol of this report
// (every trial tested) and the paper's (each walking trial tested against the 19
// others), and for draws whose walkers and runners are different persons vs one person.
#include "classification_draws.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include "experiments.hpp"

namespace posegeo::experiments {

NearestTrialTable::NearestTrialTable(const Eigen::MatrixXd& D, const std::vector<int>& frame_trial, int trials)
    : trials_(trials), frame_trial_(frame_trial) {
  const Eigen::Index n = D.rows();
  nearest_.setConstant(trials, n, std::numeric_limits<double>::infinity());
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      double& m = nearest_(frame_trial[j], i);
      const double d = D(j, i);  // = D(i, j) (symmetric), read down a column
      if (d < m) m = d;
    }
}

int NearestTrialTable::nearest_trial(int frame, const std::vector<int>& trials) const {
  const int own = frame_trial_[frame];
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  // Trials in ascending order and strict <: on a tie the earlier trial, i.e. the
  // smaller frame index of the draw's matrix, as nearest_neighbours decides.
  for (int t : trials) {
    if (t == own) continue;
    const double d = nearest_(t, frame);
    if (best < 0 || d < best_d) best = t, best_d = d;
  }
  return best;
}

DrawVotes draw_votes(const NearestTrialTable& table, const std::vector<int>& begin, const std::vector<int>& trial_class,
                     const std::vector<int>& trials) {
  DrawVotes v;
  for (int t : trials) {
    int correct = 0;
    for (int i = begin[t]; i < begin[t + 1]; ++i)
      if (trial_class[table.nearest_trial(i, trials)] == trial_class[t]) ++correct;
    v.frames.push_back(begin[t + 1] - begin[t]);
    v.correct.push_back(correct);
  }
  return v;
}

namespace {

const std::vector<Metric> kDrawMetrics{Metric::Angle, Metric::Position, Metric::Spheres, Metric::GeodesicApprox};

// One draw's result under one protocol: trials and frames tested, and right.
struct Score {
  int trials = 0, trials_right = 0, frames = 0, frames_right = 0;
  double sequence() const { return static_cast<double>(trials_right) / trials; }
  double frame() const { return static_cast<double>(frames_right) / frames; }
};

// Protocol "all": every trial of the draw is tested; "walking": only the walks
// (the paper's: each walking sequence against the 19 others, runs still references).
Score score(const DrawVotes& v, const std::vector<int>& trials, const std::vector<int>& trial_class, bool walks_only) {
  Score s;
  for (std::size_t k = 0; k < trials.size(); ++k) {
    if (walks_only && trial_class[trials[k]] != 0) continue;
    ++s.trials;
    s.frames += v.frames[k];
    s.frames_right += v.correct[k];
    if (2 * v.correct[k] > v.frames[k]) ++s.trials_right;  // a tie counts as wrong
  }
  return s;
}

nlohmann::json spread(const std::vector<double>& v) {
  return {{"min", quantile(v, 0)}, {"q05", quantile(v, 0.05)}, {"median", quantile(v, 0.5)},
          {"q95", quantile(v, 0.95)}, {"max", quantile(v, 1)}};
}

// The summary of one stratum under one protocol; `fig` gets the per-draw values.
nlohmann::json summarise(const std::map<Metric, std::vector<Score>>& scores, nlohmann::json& fig) {
  const auto& a = scores.at(Metric::Angle);
  const auto& g = scores.at(Metric::GeodesicApprox);
  const int n = static_cast<int>(a.size());
  int geo_better = 0, angle_better = 0, paper = 0;
  for (int d = 0; d < n; ++d) {
    // In whole trials: a gap of ≥ 10 points is ≥ trials/10 trials.
    const int diff = g[d].trials_right - a[d].trials_right;
    if (10 * diff >= a[d].trials) ++geo_better;
    if (-10 * diff >= a[d].trials) ++angle_better;
    if (10 * a[d].trials_right == 9 * a[d].trials && g[d].trials_right == g[d].trials) ++paper;
  }
  nlohmann::json out = {{"draws", n},
                        {"gap_at_least_10", {{"geodesic_better", static_cast<double>(geo_better) / n},
                                             {"angle_better", static_cast<double>(angle_better) / n}}},
                        {"paper_pair", static_cast<double>(paper) / n},
                        {"tested_trials_per_draw", n ? a[0].trials : 0}};
  nlohmann::json by = nlohmann::json::object();
  for (const auto& [m, s] : scores) {
    std::vector<double> seq, frame;
    std::map<int, int> counts;  // trials right -> draws
    for (const Score& x : s) {
      seq.push_back(x.sequence());
      frame.push_back(x.frame());
      ++counts[x.trials_right];
    }
    nlohmann::json dist = nlohmann::json::array();
    for (const auto& [right, c] : counts)
      dist.push_back({{"sequence_accuracy", static_cast<double>(right) / s[0].trials}, {"share", static_cast<double>(c) / n}});
    const std::string name(metric_name(m));
    by[name] = {{"mean_sequence_accuracy", mean(seq)},
                {"mean_frame_accuracy", mean(frame)},
                {"sequence_accuracy", spread(seq)},
                {"frame_accuracy", spread(frame)},
                {"sequence_accuracy_distribution", dist}};
    fig[name] = {{"sequence", seq}, {"frame", frame}};
  }
  out["by_measure"] = by;
  return out;
}

}  // namespace

nlohmann::json run_classification_draws(Context& ctx, int draws) {
  const std::vector<ManifestEntry>& manifest = ctx.data->manifest();
  const std::vector<int> walks = rows_with_label(manifest, "walk"), runs = rows_with_label(manifest, "run");
  const int k = ctx.options.quick ? 4 : 10;
  if (static_cast<int>(walks.size()) < k || static_cast<int>(runs.size()) < k)
    return skipped("needs " + std::to_string(k) + " walk and " + std::to_string(k) + " run trials; the data has " +
                   std::to_string(walks.size()) + " and " + std::to_string(runs.size()));
  // The pool: every walk, then every run (so a draw's trials, ascending in the
  // pool, are in the order of §3.3's matrix: walks, then runs, each by manifest).
  std::vector<int> rows = walks, classes(walks.size(), 0);
  rows.insert(rows.end(), runs.begin(), runs.end());
  classes.resize(rows.size(), 1);
  // The frames of §3.3 (12 Hz); --quick: 4 Hz, so the pool stays a smoke test.
  const double fps = ctx.options.quick ? 4 : 12;
  const FrameSet pool = frame_set_at_fps(ctx, rows, classes, fps);
  const int T = pool.trials();
  ctx.say("  pool: " + std::to_string(T) + " trials, " + std::to_string(pool.frames()) + " frames at " +
          std::to_string(static_cast<int>(fps)) + " Hz; one matrix per measure, then " + std::to_string(draws) +
          " draws per stratum");
  std::map<Metric, NearestTrialTable> tables;
  for (Metric m : kDrawMetrics) {
    // One matrix at a time: the pool's matrix is large, its table small.
    const Matrices D = distance_matrices(ctx, pool, {m});
    tables.emplace(m, NearestTrialTable(D.at(m), pool.frame_trial, T));
  }

  // Pool indices by class and subject.
  std::vector<int> walk_idx, run_idx, walk_other_persons;
  std::set<std::string> run_subjects;
  std::map<std::string, std::pair<std::vector<int>, std::vector<int>>> by_subject;
  for (int t = 0; t < T; ++t) {
    const ManifestEntry& e = ctx.data->entry(pool.rows[t]);
    (pool.trial_class[t] == 0 ? walk_idx : run_idx).push_back(t);
    (pool.trial_class[t] == 0 ? by_subject[e.subject].first : by_subject[e.subject].second).push_back(t);
    if (pool.trial_class[t] == 1) run_subjects.insert(e.subject);
  }
  for (int t : walk_idx)
    if (!run_subjects.count(ctx.data->entry(pool.rows[t]).subject)) walk_other_persons.push_back(t);
  std::vector<std::string> one_person_subjects;
  for (const auto& [s, wr] : by_subject)
    if (static_cast<int>(wr.first.size()) >= k && static_cast<int>(wr.second.size()) >= k) one_person_subjects.push_back(s);

  // A stratum: how its draws pick the trials (empty when it cannot).
  using Pick = std::function<std::vector<int>(std::mt19937&)>;
  auto both = [](std::vector<int> w, const std::vector<int>& r) {
    w.insert(w.end(), r.begin(), r.end());
    return w;  // walks precede runs in the pool: ascending
  };
  struct Stratum {
    std::string key, rule;
    Pick pick;
    std::string skipped;
  };
  std::vector<Stratum> strata;
  strata.push_back({"random", "any " + std::to_string(k) + " walks and any " + std::to_string(k) + " runs",
                    [&](std::mt19937& rng) {
                      std::vector<int> w = choose_sorted(rng, walk_idx, k);
                      return both(w, choose_sorted(rng, run_idx, k));
                    },
                    ""});
  strata.push_back({"different_persons",
                    "walks only of persons with no running trial in the data, so no walker is a runner",
                    [&](std::mt19937& rng) {
                      std::vector<int> w = choose_sorted(rng, walk_other_persons, k);
                      return both(w, choose_sorted(rng, run_idx, k));
                    },
                    static_cast<int>(walk_other_persons.size()) < k ? "fewer than " + std::to_string(k) +
                                                                          " walks of persons who do not run"
                                                                    : ""});
  strata.push_back({"same_person",
                    "one person's walks and runs (a person drawn among those with " + std::to_string(k) +
                        " of each, then the trials)",
                    [&](std::mt19937& rng) {
                      const auto& [w, r] = by_subject.at(one_person_subjects[uniform_below(
                          rng, static_cast<std::uint32_t>(one_person_subjects.size()))]);
                      std::vector<int> ws = choose_sorted(rng, w, k);
                      return both(ws, choose_sorted(rng, r, k));
                    },
                    one_person_subjects.empty() ? "no person has " + std::to_string(k) + " walks and " +
                                                      std::to_string(k) + " runs"
                                                : ""});

  nlohmann::json out, fig = {{"draws", draws}, {"k", k}};
  for (std::size_t si = 0; si < strata.size(); ++si) {
    const Stratum& st = strata[si];
    if (!st.skipped.empty()) {
      out[st.key] = skipped(st.skipped);
      continue;
    }
    // Its own stream per stratum: adding a stratum leaves the others' draws alone.
    std::mt19937 rng = make_stream(ctx.options.seed + static_cast<unsigned>(si), kClassificationDrawsStream);
    std::map<Metric, std::vector<Score>> all, walking;
    for (int d = 0; d < draws; ++d) {
      const std::vector<int> trials = st.pick(rng);
      for (Metric m : kDrawMetrics) {
        const DrawVotes v = draw_votes(tables.at(m), pool.begin, pool.trial_class, trials);
        all[m].push_back(score(v, trials, pool.trial_class, false));
        walking[m].push_back(score(v, trials, pool.trial_class, true));
      }
    }
    nlohmann::json fig_all, fig_walk;
    nlohmann::json s = summarise(all, fig_all);
    s["rule"] = st.rule;
    s["walking_only"] = summarise(walking, fig_walk);
    s["walking_only"]["rule"] = "only the walking trials are tested (the paper's protocol); runs stay references";
    out[st.key] = s;
    fig[st.key] = {{"all", fig_all}, {"walking_only", fig_walk}};
  }
  // The random stratum is the headline (results.json's classification.draws.{draws, …}).
  nlohmann::json result = out["random"].is_object() ? out["random"] : nlohmann::json::object();
  result["different_persons"] = out["different_persons"];
  result["same_person"] = out["same_person"];
  result["pool"] = {{"trials", T}, {"walk_trials", walk_idx.size()}, {"run_trials", run_idx.size()},
                    {"frames", pool.frames()}, {"fps", fps}, {"walk_trials_of_non_runners", walk_other_persons.size()},
                    {"one_person_subjects", one_person_subjects}};
  result["per_draw"] = {{"walk", k}, {"run", k}};
  write_figure_data(ctx, "classification_draws.json", fig);
  return result;
}

}  // namespace posegeo::experiments
