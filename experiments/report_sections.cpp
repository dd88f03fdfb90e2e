// The report's measurements of where and why we differ from the paper (issue 11):
// r per walking trial and against solver effort, the dofs behind the smallest r,
// the geodesic's regularisation, §3.3 under both protocols and over random draws,
// §3.4 over the whole two-cluster bandwidth range, and the exact geodesic's solves.
#include <algorithm>
#include <map>
#include <vector>

#include "report_common.hpp"

namespace posegeo::experiments::report {
namespace {

const char* kMeasures[] = {"angle", "position", "spheres", "geodesic-approx", "geodesic"};

std::string share(double v) { return std::isfinite(v) ? fixed(100 * v, 1) + " %" : "–"; }

}  // namespace

void ratio_departures(std::ostringstream& md, const json& R) {
  const json& ra = R.value("ratio", json());
  if (!ra.is_object() || ra.contains("skipped")) return;

  const json& per = ra.value("per_trial", json::array());
  if (!per.empty()) {
    const json& ps = ra.value("per_trial_summary", json::object());
    md << "### Which trials give the paper's 0.94?\n\n"
       << "r over every walking trial of the data, " << per[0].value("pairs", 0)
       << " random pairs of different frames in each (the §3.1 trial with its own pairs), so every minimum is "
          "over the same number of pairs: "
       << ps.value("reaching", 0) << " of " << ps.value("trials", 0)
       << " trials reach a smallest r ≥ 0.94; the median of the per-trial minima is " << num(ps, "median_of_minima", 3)
       << " (range " << num(ps, "min_of_minima", 3) << " – " << num(ps, "max_of_minima", 3) << ").";
    if (has_number(ps, "mean_min_of_25"))
      md << " A minimum over fewer pairs is biased upwards: over blocks of 25 pairs the same trials give a mean "
            "smallest r of "
         << num(ps, "mean_min_of_25", 3) << " against " << num(ps, "mean_min", 3) << " over 100.";
    const double reach = ps.value("trials", 0) ? static_cast<double>(ps.value("reaching", 0)) / ps.value("trials", 1) : 0;
    md << " So the paper's 0.94 is "
       << (reach >= 0.25 && reach <= 0.75 ? "what a typical walking trial gives"
           : reach > 0.75                 ? "below what most walking trials give"
                                          : "above what most walking trials give")
       << " (" << share(reach) << " of them reach it); " << ra.value("trial", std::string()) << " (§3.1's trial) is "
       << (get(ra, "min") < get(ps, "median_of_minima") ? "below" : "above") << " the median.\n\n";
    figure(md, R, "fig_ratio_trials.png",
           "Smallest r per walking trial (" + std::to_string(per[0].value("pairs", 0)) +
               " pairs each), with the paper's 0.94 and §3.1's trial marked");
    md << "<details><summary>The " << per.size() << " walking trials</summary>\n\n"
       << "| trial | pairs | smallest r | median r | mean smallest r over 25-pair blocks |\n|---|---|---|---|---|\n";
    for (const auto& t : per)
      md << "| " << t.value("trial", std::string()) << " | " << t.value("pairs", 0) << " | " << num(t, "min", 4)
         << " | " << num(t, "median", 4) << " | " << num(t, "min_of_25", 4) << " |\n";
    md << "\n</details>\n\n";
  }

  const json& eff = ra.value("solver_effort", json::array());
  if (!eff.empty()) {
    md << "### r against solver effort\n\n"
       << "The same " << ra.value("pairs", 0) << " pairs of " << ra.value("trial", std::string())
       << ", minimised by gradient descent with a backtracking (Armijo) line search on the same energy, started "
          "from the straight line and stopped after a fixed number of iterations, beside the converged "
          "trust-region solve.\n\n| iterations | smallest r | median r |\n|---|---|---|\n";
    double first_at_094 = -1;
    for (const auto& e : eff) {
      const std::string it = e["iterations"].is_string() ? "converged (trust region)" : e["iterations"].dump();
      md << "| " << it << " | " << num(e, "min", 4) << " | " << num(e, "median", 4) << " |\n";
      if (e["iterations"].is_number() && first_at_094 < 0 && get(e, "min") <= 0.94)
        first_at_094 = e["iterations"].get<double>();
    }
    md << "\n";
    const json& last = eff.back();
    if (std::isfinite(get(last, "min"))) {
      md << "r falls with every iteration: an unconverged curve is longer than the geodesic, so its r is "
            "nearer 1. ";
      if (first_at_094 > 0)
        md << "Gradient descent first brings the smallest r to 0.94 or below after " << fixed(first_at_094, 0)
           << " iterations; ";
      else
        md << "Within the iterations tried, gradient descent does not bring the smallest r down to 0.94; ";
      md << "the converged solve gives " << num(last, "min", 3)
         << ". The paper does not say how far its solver ran; a smallest r of 0.94 is what a first-order method "
            "stopped early gives here, so the paper's r may reflect an unconverged geodesic.\n\n";
    }
    figure(md, R, "fig_solver_effort.png",
           "r (smallest and median over the " + std::to_string(ra.value("pairs", 0)) +
               " pairs) against gradient-descent iterations; dotted: the converged trust-region solve");
  }

  const json& held = ra.value("held_dofs", json());
  if (held.is_object() && held.contains("groups")) {
    md << "### Which dofs make the smallest r?\n\n"
       << "Each geodesic of §3.1 taken apart by groups of dofs: r of the geodesic with one group put back on "
          "the straight line (the group held at the line's values), and r of the straight line with only that "
          "group taken from the geodesic. A group that carries the shortening brings r back near 1 when held "
          "and alone shortens the line by most of the geodesic's gain. In the pair with the smallest r, frames "
       << held.value("worst_pair", json::array()).dump() << " (r = " << num(held, "worst_pair_ratio", 4) << "):\n\n"
       << "| dofs | r, group held on the line: that pair | smallest over the pairs | r, only the group off the "
          "line: that pair |\n|---|---|---|---|\n";
    for (const auto& g : held["groups"])
      md << "| " << g.value("group", std::string()) << " (" << g.value("dofs", json::array()).size() << ") | "
         << num(g, "worst_pair_held", 4) << " | " << num(g, "min_held", 4) << " | " << num(g, "worst_pair_alone", 4)
         << " |\n";
    md << "\n";
    if (held.contains("explanation")) md << held["explanation"].get<std::string>() << "\n\n";
  }
}

void regularization_section(std::ostringstream& md, const json& R) {
  const json& g = R.value("geodesic_regularization", json());
  if (!g.is_object() || g.contains("skipped")) return;
  const json& ex = g.value("largest_dof_excursion", json::object());
  const json& any = g.value("largest_excursion_any_dof", json::object());
  md << "### The metric's flat directions: a regularised geodesic\n\n"
     << "J has (near-)zero columns for dofs that move almost nothing, so the discrete energy is flat along them "
        "and a converged curve may wander there. posegeo adds ε·s·Σₙ‖θₙ − θₙ₋₁‖² to the energy (s = the "
        "metric's scale along the pair, E(line) / Σₙ‖Δθₙ‖²; `--regularization`, default ε = "
     << sci(get(g, "epsilon")) << "; 0 = the bare energy). On the " << g.value("pairs", 0)
     << " pairs of §3.1, with flat dofs = " << g.value("flat_rule", std::string()) << " (here "
     << list(g.value("flat_dofs", json::array())) << "):\n\n| quantity | ε = 0 | ε = " << sci(get(g, "epsilon"))
     << " |\n|---|---|---|\n"
     << "| largest excursion of a flat dof from the line, over pairs and sample points | "
     << fixed(get(ex, "before"), 4) << " rad (" << g.value("largest_dof_before", std::string()) << ") | "
     << fixed(get(ex, "after"), 4) << " rad (" << g.value("largest_dof_after", std::string()) << ") |\n"
     << "| median over pairs of that excursion | " << num(g, "median_excursion_before", 4) << " rad | "
     << num(g, "median_excursion_after", 4) << " rad |\n"
     << "| largest excursion of any dof | " << num(any, "before", 4) << " rad (" << any.value("dof_before", std::string())
     << ") | " << num(any, "after", 4) << " rad (" << any.value("dof_after", std::string()) << ") |\n"
     << "| smallest r | " << num(g, "min_ratio_before", 6) << " | " << num(g, "min_ratio_after", 6) << " |\n"
     << "| median r | " << num(g, "median_ratio_before", 6) << " | " << num(g, "median_ratio_after", 6) << " |\n\n"
     << "The lengths change by at most " << sci(get(g, "max_relative_length_change"))
     << " relative (r alike), while the flat dofs stay near the line: the regularised curve is the one among "
        "the energy's near-minimisers nearest the line in θ, so it no longer turns the head or hands about "
        "their own axes for no reason (fig. 3a shows both curves). The largest excursions that remain are in "
        "dofs that do move F (they shorten the curve), and a larger ε would pull those back too, at a cost "
        "in length (about 2e-5 relative at ε = 1e-6 on pairs of the §3 frames, docs/limits.md).\n\n";
}

void classification_protocols(std::ostringstream& md, const json& cls) {
  md << "The paper had 1096 frames at 12 Hz for its 20 trials (about 55 per trial); ours are " << cls.value("frames", 0)
     << " frames for " << cls.value("walk", 0) + cls.value("run", 0) << " trials (about "
     << fixed(static_cast<double>(cls.value("frames", 0)) / std::max(1, cls.value("walk", 0) + cls.value("run", 0)), 0)
     << " per trial). The paper tests each *walking* sequence against the 19 others; the table above tests all "
        "20. Both protocols:\n\n"
     << "| measure | all 20 tested: sequence (frame) accuracy | walking trials tested: sequence (frame) accuracy "
        "|\n|---|---|---|\n";
  for (const char* m : kMeasures) {
    if (!cls.contains(m)) continue;
    const json& r = cls[m];
    const json& w = r.value("walking_only", json::object());
    md << "| " << m << " | " << pct(r, "sequence_accuracy") << " (" << pct(r, "frame_accuracy") << ") | "
       << pct(w, "sequence_accuracy") << " (" << pct(w, "frame_accuracy") << ") |\n";
  }
  md << "\n";
}

void classification_draws(std::ostringstream& md, const json& R) {
  const json& d = R.value("classification", json()).value("draws", json());
  if (!d.is_object()) return;
  md << "### How likely is the paper's 90 % vs 100 %?\n\n";
  if (skipped_section(md, d)) return;
  const json& pool = d.value("pool", json::object());
  md << "The task is near ceiling on this data, so one draw of 10 + 10 trials says little. One distance matrix "
        "per measure over the frames of every walking and running trial ("
     << pool.value("walk_trials", 0) << " + " << pool.value("run_trials", 0) << " trials, " << pool.value("frames", 0)
     << " frames at " << num(pool, "fps", 0) << " Hz), then " << d.value("draws", 0) << " random draws of "
     << d.value("per_draw", json::object()).value("walk", 0) << " + " << d.value("per_draw", json::object()).value("run", 0)
     << " trials, each classified leave-one-trial-out as above.\n\n";
  auto block = [&](const json& s, const std::string& title) {
    if (!s.is_object()) return;
    if (s.contains("skipped")) {
      md << "*" << title << ":* skipped: " << s["skipped"].get<std::string>() << "\n\n";
      return;
    }
    const json& gap = s.value("gap_at_least_10", json::object());
    md << "**" << title << "** (" << s.value("draws", 0) << " draws; " << s.value("rule", std::string())
       << "): geodesic-approx better than angle by ≥ 10 points of sequence accuracy in "
       << share(get(gap, "geodesic_better")) << " of the draws, angle better by ≥ 10 in "
       << share(get(gap, "angle_better")) << "; exactly the paper's pair (angle 90 %, geodesic-approx 100 %) in "
       << share(get(s, "paper_pair")) << ".\n\n"
       << "| measure | mean sequence accuracy | 5–95 % of draws | mean frame accuracy |\n|---|---|---|---|\n";
    for (const char* m : kMeasures) {
      const json& b = s.value("by_measure", json::object()).value(m, json());
      if (!b.is_object()) continue;
      const json& q = b.value("sequence_accuracy", json::object());
      md << "| " << m << " | " << pct(b, "mean_sequence_accuracy") << " | " << pct(q, "q05") << " – " << pct(q, "q95")
         << " | " << pct(b, "mean_frame_accuracy") << " |\n";
    }
    md << "\n";
  };
  block(d, "Any walkers and runners, every trial tested");
  block(d.value("walking_only", json()), "The same draws, walking trials tested (the paper's protocol)");
  block(d.value("different_persons", json()), "Walkers and runners different persons");
  block(d.value("same_person", json()), "Walkers and runners one person");
  figure(md, R, "fig_draws.png",
         "Sequence and frame accuracy over " + std::to_string(d.value("draws", 0)) +
             " random draws of the trials, both protocols (dashed: the paper's 90 % and 100 %)");
}

void clustering_analyses(std::ostringstream& md, const json& R, const json& clu, const std::string& figure_suffix) {
  const json& scan = clu.value("bandwidth_scan", json());
  if (!scan.is_object() || scan.empty()) return;
  const json& an = clu.value("analyses", json::object());
  md << "The paper chose its bandwidth \"to achieve the correct number of clusters\", which is what the table "
        "above does (the first bandwidth found with two clusters); it leaves open *which* of the bandwidths "
        "that give two clusters. Per task we find the whole two-cluster range (bisection in log h) and run "
        "medoid-shift at "
     << an.value("grid_points", 0) << " log-spaced bandwidths across it.\n\n"
     << "| measure | first found (table above) | worst – best over the range | mean over the range | equal class "
        "sizes | agreement with the gait phase |\n|---|---|---|---|---|---|\n";
  std::vector<std::string> names(std::begin(kMeasures), std::end(kMeasures));
  names.push_back("angle-without-extremities");
  const json& det = an.value("measures", json::object());
  for (const std::string& m : names) {
    if (!scan.contains(m)) continue;
    const json& s = scan[m];
    const json& e = det.value(m, json::object()).value("equal_length", json::object());
    const json& ph = det.value(m, json::object()).value("phase", json::object());
    md << "| " << m << " | " << pct(s, "first_found") << " | " << pct(s, "min") << " – " << pct(s, "max") << " | "
       << pct(s, "mean") << " | " << pct(e, "mean_accuracy") << " (range " << pct(e, "scan_min") << " – "
       << pct(e, "scan_max") << ") | " << pct(ph, "share") << " |\n";
  }
  md << "\nColumns: the mean over tasks of each task's worst and best accuracy over its two-cluster range; "
        "\"equal class sizes\": each task's longer trial cut to the shorter's length ("
     << fixed(get(an, "equal_length_mean_frames_per_class"), 0)
     << " frames per class on average), where all frames in one cluster score 50 %; gait phase: "
     << an.value("phase_rule", std::string()) << ". ";
  const json& ext = an.value("extremity_dofs", json::array());
  if (!ext.empty())
    md << "angle-without-extremities: the angle measure without the " << ext.size() << " dofs of "
       << "wrists, hands, fingers, thumbs and toes, which make up "
       << share(get(an, "extremity_share_of_squared_angle_distance"))
       << " of the squared angle distances while moving little. ";
  // Which measures split by phase rather than by walk/run?
  std::vector<std::string> by_phase;
  for (const std::string& m : names) {
    const json& d = det.value(m, json::object());
    const double p = get(d.value("phase", json::object()), "share"), w = get(d.value("walk_run", json::object()), "share");
    if (std::isfinite(p) && std::isfinite(w) && p > w) by_phase.push_back(m + " (" + share(p) + " vs " + share(w) + ")");
  }
  if (!by_phase.empty()) {
    md << "Clusters that follow the gait phase more than walk/run: ";
    for (std::size_t i = 0; i < by_phase.size(); ++i) md << (i ? ", " : "") << by_phase[i];
    md << ".";
  }
  md << "\n\n";
  figure(md, R, "fig_bandwidth_scan" + figure_suffix + ".png",
         "Clustering accuracy against the bandwidth, across each task's two-cluster range, per measure");
  if (figure_suffix.empty())
    figure(md, R, "fig_clustering_follows.png",
           "Agreement of each measure's two clusters with walk/run and with the gait phase");
}

void exact_solves(std::ostringstream& md, const json& R) {
  const json& ex = R.value("exact", json());
  if (!ex.is_object() || !ex.value("enabled", false)) return;
  md << "Exact geodesics: " << num(ex, "seconds", 1) << " s for the matrix at " << num(ex, "frame_rate", 0)
     << " Hz";
  const json& st = ex.value("status_counts", json::object());
  if (st.is_object() && !st.empty()) {
    long all = 0;
    for (const auto& [k, v] : st.items()) all += v.get<long>();
    md << "; the " << all << " solves ended: ";
    bool first = true;
    for (const auto& [k, v] : st.items()) {
      md << (first ? "" : ", ") << k << " " << v.get<long>();
      first = false;
    }
  }
  if (ex.contains("method")) md << ". " << ex["method"].get<std::string>();
  md << ".\n\n";
}

}  // namespace posegeo::experiments::report
