// report.md: one section per experiment, our numbers beside the paper's, the
// trials used, the figures, and notes on where and why we differ.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "experiments.hpp"

namespace posegeo::experiments {
namespace {

using nlohmann::json;

bool has_number(const json& j, const std::string& key) {
  return j.is_object() && j.contains(key) && j[key].is_number();
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string sci(double v) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

std::string num(const json& j, const std::string& key, int digits = 3) {
  return has_number(j, key) ? fixed(j[key].get<double>(), digits) : "–";
}

std::string pct(const json& j, const std::string& key) {
  return has_number(j, key) ? fixed(100 * j[key].get<double>(), 1) + " %" : "–";
}

double get(const json& j, const std::string& key) {
  return has_number(j, key) ? j[key].get<double>() : std::nan("");
}

std::string list(const json& a) {
  std::string s;
  if (!a.is_array()) return s;
  for (const auto& x : a) {
    if (!s.empty()) s += ", ";
    s += x.is_string() ? x.get<std::string>() : x.dump();
  }
  return s;
}

bool skipped_section(std::ostringstream& md, const json& r) {
  if (r.is_object() && r.contains("skipped")) {
    md << "**Skipped:** " << r["skipped"].get<std::string>() << "\n\n";
    return true;
  }
  if (!r.is_object()) {
    md << "**Not run.**\n\n";
    return true;
  }
  return false;
}

void figure(std::ostringstream& md, const json& results, const std::string& name, const std::string& caption) {
  const json& f = results.value("figures", json::object());
  bool present = false;
  for (const auto& x : f.value("files", json::array()))
    if (x == "figures/" + name) present = true;
  if (present) md << "![" << caption << "](figures/" << name << ")\n\n*" << caption << "*\n\n";
  else md << "*(" << name << " was not drawn: figures " << f.value("status", std::string("missing")) << ")*\n\n";
}

const char* kMeasureOrder[] = {"angle", "position", "spheres", "geodesic-approx", "geodesic"};

void classification_table(std::ostringstream& md, const json& c, bool with_paper) {
  md << "| measure | frame accuracy | sequence accuracy (majority vote) | misclassified trials |"
     << (with_paper ? " paper |" : "") << "\n|---|---|---|---|" << (with_paper ? "---|" : "") << "\n";
  for (const char* m : kMeasureOrder) {
    if (!c.contains(m)) continue;
    const json& r = c[m];
    std::string paper;
    if (std::string(m) == "angle") paper = "90 %";
    else if (std::string(m) == "geodesic-approx") paper = "100 %";
    else paper = "–";
    md << "| " << m << " | " << pct(r, "frame_accuracy") << " | " << pct(r, "sequence_accuracy") << " | "
       << (r.value("misclassified_trials", json::array()).empty() ? std::string("none")
                                                                    : list(r["misclassified_trials"]))
       << " |" << (with_paper ? " " + paper + " |" : "") << "\n";
  }
  const json& b = c.value("baseline", json::object());
  md << "| *baseline: majority class* | " << pct(b, "frame_accuracy") << " | " << pct(b, "sequence_accuracy")
     << " | |" << (with_paper ? " – |" : "") << "\n\n";
}

void clustering_table(std::ostringstream& md, const json& c, bool with_paper) {
  md << "| measure | mean accuracy | median | balanced accuracy | frames in the smaller cluster | tasks without 2 "
        "clusters |"
     << (with_paper ? " paper |" : "") << "\n|---|---|---|---|---|---|" << (with_paper ? "---|" : "") << "\n";
  for (const char* m : kMeasureOrder) {
    if (!c.contains(m)) continue;
    const json& r = c[m];
    std::string paper = std::string(m) == "angle" ? "60 %" : std::string(m) == "geodesic-approx" ? "65 %" : "–";
    md << "| " << m << " | " << pct(r, "mean_accuracy") << " | " << pct(r, "median_accuracy") << " | "
       << pct(r, "mean_balanced_accuracy") << " | " << pct(r, "mean_smaller_cluster_share") << " | "
       << r.value("tasks_without_two_clusters", 0) << " of " << c.value("tasks", 0) << " |"
       << (with_paper ? " " + paper + " |" : "") << "\n";
  }
  md << "| *baseline: all frames in one cluster* | " << pct(c.value("baseline", json::object()), "mean_accuracy")
     << " | | 50.0 % | 0 % | |" << (with_paper ? " – |" : "") << "\n\n";
  md << "Balanced accuracy = the mean of the walk and the run recall under the better matching; any split "
        "that ignores the classes scores 50 %, so it is not inflated by the walks having more frames than "
        "the runs (the baseline row).\n\n";
}

void walk_run_data(std::ostringstream& md, const json& c) {
  md << "Data: " << c.value("walk", 0) << " walking trials (" << list(c.value("walk_trials", json::array()))
     << ") and " << c.value("run", 0) << " running trials (" << list(c.value("run_trials", json::array()))
     << "), every frame at " << num(c, "fps", 0) << " Hz (every 10th of 120 Hz, from index 0): "
     << c.value("frames", 0) << " frames (" << c.value("walk_frames", 0) << " walk, " << c.value("run_frames", 0)
     << " run). Angles read onto the reference skeleton " << c.value("skeleton", std::string()) << ".\n\n";
}

}  // namespace

std::string format_report(const json& R) {
  std::ostringstream md;
  const json& data = R.value("data", json::object());
  md << "# Reproduction of Hauberg & Pedersen, \"Spatial measures between human poses for classification "
        "and understanding\" (AMDO 2012)\n\n";
  md << "Generated by `posegeo reproduce`"
     << (R.value("quick", false) ? " with `--quick` (fewer pairs and trials: the numbers are a smoke test, "
                                   "not the reproduction)"
                                 : "")
     << ". Data: `" << data.value("dir", std::string()) << "` (" << data.value("trials", 0) << " trials, "
     << data.value("frames", 0L) << " frames; " << data.value("loaded_trials", 0)
     << " trials loaded). Seed " << R.value("seed", 0u) << " (std::mt19937, portable sampling: the same "
     << "trials on every platform; another `--seed` picks others). " << R.value("threads", 0)
     << " threads; " << num(R, "seconds", 1) << " s in all.\n\n";
  md << "Measures (conventions.md): `angle` = ‖θ₁ − θ₂‖ (radians); `position` = ‖F(θ₁) − F(θ₂)‖; "
        "`spheres` = bone-length-weighted angles between bone directions; `geodesic-approx` = length of "
        "the image under F of the straight line in angle space, N = 10 segments; `geodesic` = the "
        "length of the discrete geodesic (N = 10) found by a trust-region solve"
     << (R.value("exact", false) ? "" : " (run only with `--exact`; not in this run)") << ". "
     << "Lengths are in the ASF unit (CMU: 1 unit = 5.64 cm). Experiments that compare frames of "
        "different trials (2a/b, 3, 4) evaluate F on one reference skeleton, `"
     << data.value("reference_skeleton", std::string())
     << "` (the first trial's), reading each trial's angles by bone name, so that body size does not "
        "separate persons; experiments within one trial (1, 2c, 5) use that trial's own skeleton.\n\n";
  if (!data.value("warnings", json::array()).empty())
    md << "Data warnings: " << list(data["warnings"]) << "\n\n";
  if (R.contains("viewer") && R["viewer"].contains("page"))
    md << "To look at the poses: [viewer.html](viewer.html) (open it in a browser, offline) shows the §3.1 "
          "pairs with the smallest, median and largest ratio (straight line and geodesic side by side) and the "
          "two persons' MDS embeddings of §3.2 (hover a point to see its pose).\n\n";

  // 1 ---------------------------------------------------------------------------------------------
  md << "## 1. Quality of the straight-line approximation (paper §3.1, fig. 3)\n\n";
  const json& ra = R.value("ratio", json());
  if (!skipped_section(md, ra)) {
    md << "Random pairs of different frames of walking trial " << ra.value("trial", std::string())
       << "; for each pair the exact discrete geodesic (N = " << ra.value("segments", 0)
       << " segments, i.e. 11 sample points θ₀…θ₁₀ with the ends fixed) and the straight line; "
          "r = L(geodesic) / L(line) (eq. 8).\n\n";
    md << "| quantity | ours | paper |\n|---|---|---|\n";
    md << "| pairs | " << ra.value("pairs", 0) << " | 100 |\n";
    md << "| smallest r | " << num(ra, "min", 4) << " | 0.94 |\n";
    md << "| 5 % quantile of r | " << num(ra, "q05", 4) << " | – |\n";
    md << "| median r | " << num(ra, "median", 4) << " | close to 1 |\n";
    md << "| largest r | " << num(ra, "max", 4) << " | ≤ 1 |\n";
    md << "| pairs with r < 0.99 | " << ra.value("below_0_99", 0) << " | – |\n";
    md << "| solves converged | " << ra.value("converged", 0) << " of " << ra.value("pairs", 0) << " | – |\n\n";
    if (ra.contains("worst_pair_largest_turns") && !ra["worst_pair_largest_turns"].empty()) {
      md << "In the pair with the smallest r the straight line turns most: ";
      bool first = true;
      for (const auto& t : ra["worst_pair_largest_turns"]) {
        md << (first ? "" : ", ") << t.value("dof", std::string()) << " by " << num(t, "degrees", 0) << "°";
        first = false;
      }
      md << ".\n\n";
    }
    if (ra.contains("other_trials") && !ra["other_trials"].empty()) {
      md << "Beyond the paper: how much r depends on the trial (other walking trials drawn with the same seed, "
         << ra["other_trials"][0].value("pairs", 0) << " random pairs each).\n\n"
         << "| trial | smallest r | median r | largest turns in the worst pair |\n|---|---|---|---|\n";
      for (const auto& o : ra["other_trials"]) {
        md << "| " << o.value("trial", std::string()) << " | " << num(o, "min", 3) << " | " << num(o, "median", 3)
           << " | ";
        bool first = true;
        for (const auto& t : o.value("worst_pair_largest_turns", json::array())) {
          md << (first ? "" : ", ") << t.value("dof", std::string()) << " " << num(t, "degrees", 0) << "°";
          first = false;
        }
        md << " |\n";
      }
      md << "\n";
    }
    const double mn = get(ra, "min");
    if (std::isfinite(mn))
      md << (mn >= 0.94 ? "As in the paper, the straight line is nearly as short as the geodesic: the "
                          "geodesic-approx measure over-estimates the geodesic distance by at most "
                        : "Our smallest ratio is below the paper's 0.94: the straight line over-estimates "
                          "the geodesic distance by up to ")
         << fixed(100 * (1 / mn - 1), 1) << " % for these pairs.\n\n";
    figure(md, R, "fig3a.png",
           "Fig. 3a: the pair with the smallest r: straight line and geodesic in joint angles, projected "
           "onto the first two principal components of their 22 sample points, over trace(JᵀJ) in that plane");
    figure(md, R, "fig3b.png", "Fig. 3b: histogram of r");
  }

  // 2 ---------------------------------------------------------------------------------------------
  md << "## 2. Dimensionality reduction with classical MDS (paper §3.2, fig. 4)\n\n";
  md << "### 2a/b. The walks of two persons\n\n";
  const json& tp = R.value("mds_two_persons", json());
  if (!skipped_section(md, tp)) {
    md << "Trials " << list(tp.value("trials", json::array())) << " (persons "
       << list(tp.value("persons", json::array())) << "), every " << tp.value("stride", 0) << "th frame ("
       << num(tp, "fps", 0) << " Hz): " << list(tp.value("frames", json::array()))
       << " frames. The silhouette of the person labels (−1…1) says how far the measure keeps the two "
          "persons apart: near 1 = two separate groups, near 0 = one mixed group.\n\n";
    md << "| measure | person silhouette (full distances) | person silhouette (2-D MDS) | first-component share | paper |\n"
          "|---|---|---|---|---|\n";
    md << "| angle | " << num(tp["angle"], "person_silhouette") << " | " << num(tp["angle"], "person_silhouette_2d")
       << " | " << pct(tp["angle"], "first_component_share") << " | two modes, one per person |\n";
    md << "| geodesic-approx | " << num(tp["geodesic-approx"], "person_silhouette") << " | "
       << num(tp["geodesic-approx"], "person_silhouette_2d") << " | "
       << pct(tp["geodesic-approx"], "first_component_share") << " | one mode |\n\n";
    const double sa = get(tp["angle"], "person_silhouette"), sg = get(tp["geodesic-approx"], "person_silhouette");
    if (std::isfinite(sa) && std::isfinite(sg))
      md << (sa > sg ? "As in the paper, the angle measure keeps the persons further apart than the geodesic "
                       "approximation does."
                     : "Unlike the paper, the geodesic approximation does not mix the two persons more than the "
                       "angle measure does for this pair of trials.")
         << "\n\n";
    figure(md, R, "fig4a.png", "Fig. 4a: MDS embedding under the angle measure, coloured by person");
    figure(md, R, "fig4b.png", "Fig. 4b: MDS embedding under geodesic-approx, coloured by person");
  }
  md << "### 2c. Share of the first MDS component in every trial\n\n";
  const json& fc = R.value("mds_first_component", json());
  if (!skipped_section(md, fc)) {
    md << "For each of " << fc.value("sequences", 0) << " trials ("
       << (fc.value("sequences", 0) == data.value("trials", -1) ? std::string("every trial of the data")
                                                                : list(fc.value("trials", json::array())))
       << "), the frames of that trial only (every k-th "
       << "frame from index 0, k = ⌈frames / " << fc.value("max_frames", 0) << "⌉, so at most "
       << fc.value("max_frames", 0) << " frames), the matrix of each measure, classical MDS, and the share "
          "of the first component (first_component_share). Two-sided Mann–Whitney U test between the two "
          "samples (as in the paper); since both samples come from the same trials we also give the "
          "paired sign test.\n\n";
    md << "| quantity | angle | geodesic-approx | paper |\n|---|---|---|---|\n";
    md << "| median share | " << pct(fc["angle"], "median") << " | " << pct(fc["geodesic-approx"], "median")
       << " | modes near 40 % vs 80 % |\n";
    md << "| histogram peak (5 % bins) | " << pct(fc["angle"], "histogram_mode") << " | "
       << pct(fc["geodesic-approx"], "histogram_mode") << " | 40 % vs 80 % |\n";
    md << "| quartiles | " << pct(fc["angle"], "q1") << " – " << pct(fc["angle"], "q3") << " | "
       << pct(fc["geodesic-approx"], "q1") << " – " << pct(fc["geodesic-approx"], "q3") << " | – |\n";
    md << "| Mann–Whitney U, two-sided p | " << sci(get(fc, "mann_whitney_p")) << " (U = "
       << num(fc, "mann_whitney_u", 0) << ", z = " << num(fc, "mann_whitney_z", 2) << ") | | < 1e-6 |\n";
    md << "| trials where geodesic-approx's share is larger | " << fc.value("geodesic_larger", 0) << " of "
       << fc.value("sequences", 0) << " (sign test p = " << sci(get(fc, "sign_test_p")) << ") | | – |\n\n";
    figure(md, R, "fig4c.png", "Fig. 4c: histograms of the first-component share over all trials");
  }

  // 3 ---------------------------------------------------------------------------------------------
  md << "## 3. Walk/run classification (paper §3.3)\n\n";
  const json& cl = R.value("classification", json());
  if (!skipped_section(md, cl)) {
    walk_run_data(md, cl);
    md << "Leave one trial out: each of its frames takes the class of its nearest neighbour among all "
          "frames of the other trials (one distance matrix over all frames); a trial takes the class of "
          "most of its frames (a tie counts as wrong). The paper reports 90 % (angle) and 100 % "
          "(geodesic-approx).\n\n";
    classification_table(md, cl, true);
  }
  md << "### Control: walks and runs of one person (not in the paper)\n\n";
  const json& cl1 = R.value("classification_one_person", json());
  if (!skipped_section(md, cl1)) {
    md << "Most walking and running trials of the data come from different persons (runs: subjects 02, 09, "
          "16 only), so a measure can tell walk from run by who moves. Here all trials are of subject "
       << cl1.value("subject", std::string()) << ".\n\n";
    walk_run_data(md, cl1);
    classification_table(md, cl1, false);
  }

  // 4 ---------------------------------------------------------------------------------------------
  md << "## 4. Walk/run clustering with medoid-shift (paper §3.4)\n\n";
  const json& cu = R.value("clustering", json());
  if (!skipped_section(md, cu)) {
    md << "The trials of §3: for every (walk, run) pair (" << cu.value("tasks", 0) << " tasks), medoid-shift "
          "with a Gaussian kernel on that pair's frames, the bandwidth searched (bandwidth_for_clusters) "
          "until exactly two clusters result; the score is the share of frames in the right cluster under "
          "the best matching of clusters to classes, averaged over tasks. Tasks where no bandwidth gives two "
          "clusters are counted and left out of the mean (the baseline is then given on the same tasks).\n\n";
    clustering_table(md, cu, true);
  }
  md << "### Control: walks and runs of one person\n\n";
  const json& cu1 = R.value("clustering_one_person", json());
  if (!skipped_section(md, cu1)) {
    md << "Subject " << cu1.value("subject", std::string()) << ", the trials of the classification control ("
       << cu1.value("tasks", 0) << " tasks).\n\n";
    clustering_table(md, cu1, false);
  }

  md << "### All five measures, with the exact geodesic\n\n";
  const json& ce = R.value("classification_exact", json());
  const json& ue = R.value("clustering_exact", json());
  if (!ce.is_object()) {
    md << "Not in this run (`--exact` computes it: one trust-region solve per pair of frames, so the trials "
          "of §3 are compared at a lower frame rate).\n\n";
  } else if (!skipped_section(md, ce)) {
    md << "The trials of §3 at " << num(ce, "fps", 0) << " Hz (" << ce.value("frames", 0)
       << " frames): one exact discrete geodesic (N = 10) per pair of frames, about 5 ms each between "
          "frames of different trials, would take about 7 minutes for every pair at 12 Hz on 2 cores, "
          "so here all five measures are compared on the same, sparser frames.\n\n";
    classification_table(md, ce, false);
    if (ue.is_object() && !ue.contains("skipped")) clustering_table(md, ue, false);
  }

  // 5 ---------------------------------------------------------------------------------------------
  md << "## 5. The mean pose (paper fig. 1b)\n\n";
  const json& mp = R.value("mean_pose", json());
  if (!skipped_section(md, mp)) {
    md << "Jumping jacks of trial " << mp.value("trial", std::string()) << ": its first "
       << num(mp, "window_seconds", 0) << " s (the trial goes on with other exercises), at " << num(mp, "fps", 0)
       << " Hz: " << mp.value("frames", 0) << " frames, on the trial's own skeleton. The Euclidean mean "
          "averages the joint positions F(θᵢ). The intrinsic mean minimises Σᵢ d(θ, θᵢ)² with d = "
          "geodesic-approx (N = 10), by BFGS with a line search (Ceres GradientProblemSolver) on the "
          "gradient in closed form from the Jacobian (∂θₙ/∂θ = (1 − n/N)·I along the line), started at "
          "the mean of the angles (gradient steps scaled by the metric G = JᵀJ, a Karcher-mean-style "
          "iteration, crawled along the valleys of the arm angles): "
       << mp.value("iterations", 0) << " iterations, " << (mp.value("converged", false) ? "converged" : "not converged")
       << ".\n\n";
    md << "| mean | largest bone-length error | mean bone-length error | worst bone | Σᵢ d(θ, θᵢ)² |\n"
          "|---|---|---|---|---|\n";
    auto row = [&](const std::string& label, const json& r, const std::string& obj) {
      md << "| " << label << " | " << (has_number(r, "max_relative_bone_error")
                                            ? sci(100 * r["max_relative_bone_error"].get<double>()) + " %"
                                            : "–")
         << " | "
         << (has_number(r, "mean_relative_bone_error") ? sci(100 * r["mean_relative_bone_error"].get<double>()) + " %"
                                                       : "–")
         << " | " << r.value("worst_bone", std::string()) << " | " << obj << " |\n";
    };
    row("Euclidean mean of joint positions", mp.value("euclidean_mean", json::object()), "– (not a pose)");
    row("mean of the joint angles", mp.value("angle_mean", json::object()), num(mp, "objective_angle_mean", 2));
    row("intrinsic mean (geodesic-approx)", mp.value("intrinsic_mean", json::object()),
        num(mp, "objective_intrinsic_mean", 2));
    md << "\nThe paper shows (fig. 1b) that the Euclidean mean of joint positions is not a valid pose; "
          "the intrinsic mean is F(θ*) of a pose θ*, so its bone lengths are exact up to rounding. The "
          "root-mean-square gap between the two means is "
       << num(mp, "rms_joint_gap_euclidean_vs_intrinsic", 2) << " length units per joint.\n\n";
    figure(md, R, "fig1b.png", "Fig. 1b: Euclidean mean of joint positions vs the intrinsic mean (front view)");
  }

  // Seeds ------------------------------------------------------------------------------------------
  md << "## Control: other draws of the trials for §3.3 and §3.4 (not in the paper)\n\n";
  const json& ss = R.value("seed_sensitivity", json());
  if (!skipped_section(md, ss)) {
    md << "The same classification and clustering on the walk/run selections of seeds "
       << list(ss.value("seeds", json::array())) << " (" << ss.value("walk", 0) << " + " << ss.value("run", 0)
       << " trials each): mean (smallest – largest) over the draws.\n\n";
    md << "| measure | sequence accuracy | frame accuracy | clustering accuracy | clustering balanced accuracy |\n"
          "|---|---|---|---|---|\n";
    auto cell = [&](const json& x) {
      if (!x.is_object()) return std::string("–");
      return fixed(100 * get(x, "mean"), 1) + " % (" + fixed(100 * get(x, "min"), 0) + " – " +
             fixed(100 * get(x, "max"), 0) + " %)";
    };
    for (const char* m : kMeasureOrder) {
      if (!ss.contains(m)) continue;
      const json& r = ss[m];
      md << "| " << m << " | " << cell(r.value("sequence_accuracy", json())) << " | "
         << cell(r.value("frame_accuracy", json())) << " | " << cell(r.value("clustering_mean_accuracy", json()))
         << " | " << cell(r.value("clustering_balanced_accuracy", json())) << " |\n";
    }
    const json& v = ss.value("sequence_accuracy_geodesic_vs_angle", json::object());
    md << "\nSequence accuracy of geodesic-approx against angle over these draws: higher in "
       << v.value("higher", 0) << ", equal in " << v.value("equal", 0) << ", lower in " << v.value("lower", 0)
       << ".\n\n";
  }

  // Notes ------------------------------------------------------------------------------------------
  md << "## Where and why we differ from the paper\n\n";
  md << "* **Trials.** The paper does not list its trials. Ours are drawn from the manifest labels with seed "
     << R.value("seed", 0u) << " and listed above (another `--seed` draws others); with 10 trials per class "
        "one trial is 5 % of a sequence accuracy, so differences of one trial are within the draw (see the "
        "control over other draws).\n";
  if (ra.is_object() && has_number(ra, "min")) {
    const double mn = get(ra, "min");
    double other_lo = 2, other_hi = -1, max_turn = 0;
    std::string turn_dof, turn_trial;
    for (const auto& o : ra.value("other_trials", json::array())) {
      other_lo = std::min(other_lo, get(o, "min"));
      other_hi = std::max(other_hi, get(o, "min"));
      for (const auto& t : o.value("worst_pair_largest_turns", json::array()))
        if (get(t, "degrees") > max_turn)
          max_turn = get(t, "degrees"), turn_dof = t.value("dof", std::string()), turn_trial = o.value("trial", std::string());
    }
    md << "* **Ratio (§3.1).** Our smallest r is " << fixed(mn, 3) << " (paper 0.94) and the median "
       << fixed(get(ra, "median"), 3) << ". ";
    if (other_hi >= 0)
      md << "The smallest r depends strongly on the trial: " << fixed(other_lo, 3) << " to " << fixed(other_hi, 3)
         << " in the other walking trials. ";
    if (max_turn > 360)
      md << "Where it is far below the paper's, a joint angle winds through whole turns in the data ("
         << turn_dof << " changes by " << fixed(max_turn, 0) << "° between the two frames of " << turn_trial
         << "): the straight line in angle space follows every turn, the geodesic does not, so the line is "
            "much longer. ";
    std::vector<std::string> near_one;
    for (const auto& o : ra.value("other_trials", json::array()))
      if (get(o, "min") >= 0.94) near_one.push_back(o.value("trial", std::string()));
    if (!near_one.empty()) {
      md << "The paper's \"all close to 1, smallest 0.94\" holds (over the pairs drawn) in ";
      for (std::size_t i = 0; i < near_one.size(); ++i) md << (i ? ", " : "") << near_one[i];
      md << ".";
    }
    md << "\n";
  }
  if (fc.is_object() && fc.contains("angle")) {
    md << "* **First-component share (§3.2).** Histogram peaks at " << pct(fc["angle"], "histogram_mode")
       << " (angle) and " << pct(fc["geodesic-approx"], "histogram_mode") << " (geodesic-approx), medians "
       << pct(fc["angle"], "median") << " and " << pct(fc["geodesic-approx"], "median")
       << ", against modes near 40 % and 80 % in the paper; the direction and the significance agree (p = "
       << sci(get(fc, "mann_whitney_p")) << "). Our set of trials is not the paper's (it used the whole CMU "
          "database), and the trials here are down-sampled.\n";
  }
  if (cl.is_object() && cl.contains("angle")) {
    const double a = get(cl["angle"], "sequence_accuracy"), g = get(cl["geodesic-approx"], "sequence_accuracy");
    md << "* **Classification (§3.3).** We measure " << fixed(100 * a, 0) << " % (angle) and " << fixed(100 * g, 0)
       << " % (geodesic-approx) sequence accuracy against the paper's 90 % and 100 %";
    const json& wrong = cl["geodesic-approx"].value("misclassified_trials", json::array());
    if (!wrong.empty()) md << " (geodesic-approx misclassifies " << list(wrong) << ")";
    md << ". ";
    if (cl1.is_object() && cl1.contains("angle"))
      md << "Within one person (subject " << cl1.value("subject", std::string()) << ") the frame accuracies are "
         << pct(cl1["angle"], "frame_accuracy") << " (angle) and " << pct(cl1["geodesic-approx"], "frame_accuracy")
         << " (geodesic-approx), against " << pct(cl["angle"], "frame_accuracy") << " and "
         << pct(cl["geodesic-approx"], "frame_accuracy")
         << " across persons. ";
    double lowest = 1;
    for (const char* m : kMeasureOrder)
      if (cl.contains(m)) lowest = std::min(lowest, get(cl[m], "sequence_accuracy"));
    if (lowest >= 0.9)
      md << "The task is easy for every measure (every sequence accuracy is at least " << fixed(100 * lowest, 0)
         << " %; the majority-class baseline gets " << pct(cl["baseline"], "frame_accuracy") << " of the frames). ";
    const json& ss_ = R.value("seed_sensitivity", json());
    if (ss_.is_object() && ss_.contains("sequence_accuracy_geodesic_vs_angle")) {
      const json& v = ss_["sequence_accuracy_geodesic_vs_angle"];
      md << "Over " << ss_.value("seeds", json::array()).size() << " other draws of the trials, geodesic-approx "
         << "has the higher sequence accuracy in " << v.value("higher", 0) << ", the same in " << v.value("equal", 0)
         << " and the lower in " << v.value("lower", 0) << " (mean "
         << pct(ss_["geodesic-approx"]["sequence_accuracy"], "mean") << " against "
         << pct(ss_["angle"]["sequence_accuracy"], "mean") << " for angle).";
    }
    md << "\n";
  }
  if (cu.is_object() && cu.contains("angle")) {
    md << "* **Clustering (§3.4).** Mean accuracies " << pct(cu["angle"], "mean_accuracy") << " (angle) and "
       << pct(cu["geodesic-approx"], "mean_accuracy") << " (geodesic-approx) against the paper's 60 % and 65 %; "
          "but the walks have more frames than the runs, so putting all frames in one cluster already scores "
       << pct(cu["baseline"], "mean_accuracy") << ". The balanced accuracies ("
       << pct(cu["angle"], "mean_balanced_accuracy") << " and " << pct(cu["geodesic-approx"], "mean_balanced_accuracy")
       << ") say how far each measure's two clusters follow walk/run at all. The paper does not say how its "
          "bandwidth was chosen; ours is searched per task until exactly two clusters result "
          "(bandwidth_for_clusters), the first such bandwidth found. The smaller cluster holds "
       << pct(cu["geodesic-approx"], "mean_smaller_cluster_share") << " (geodesic-approx) and "
       << pct(cu["angle"], "mean_smaller_cluster_share") << " (angle) of the frames on average, the smaller of the two trials "
       << pct(json{{"x", 1 - get(cu["baseline"], "mean_accuracy")}}, "x")
       << ": where the balanced accuracy is near 50 %, the two clusters cut across both trials instead of "
          "separating them. We did not tune the "
          "bandwidth rule towards the paper's numbers.\n";
  }
  md << "* **Down-sampling.** 12 Hz (every 10th frame from index 0) for §3.3/3.4 as in the paper; for 2c at most "
     << (fc.is_object() ? fc.value("max_frames", 0) : 0)
     << " frames per trial (every k-th frame), to keep all trials within the time budget.\n";
  md << "* **Skeleton.** Cross-trial comparisons use one reference skeleton (see top). With each person's own "
        "skeleton, body size alone would separate persons under every position-based measure.\n\n";

  md << "## Acknowledgement\n\n"
        "The data used in this project was obtained from mocap.cs.cmu.edu. The database was created with "
        "funding from NSF EIA-0196217.\n";
  return md.str();
}

}  // namespace posegeo::experiments
